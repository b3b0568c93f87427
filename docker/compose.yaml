# graspd as a service on a lab machine:
#
#   export GRASPD_TOKEN=$(openssl rand -hex 16)      # clients need the same token
#   docker compose -f docker/compose.yaml up -d --build
#   graspctl --connect 127.0.0.1:7350 --token "$GRASPD_TOKEN" info
#
# The port is published on the host's loopback only. To serve the lab's network, publish it on
# the host's address instead ("7350:7350"): every TCP client must then authenticate with the
# token, and the token travels unencrypted, so keep it to a trusted network (or an SSH tunnel).
# The data volume keeps the store, the cache and every job's results across restarts and image
# upgrades; `docker compose down` keeps it, `down -v` deletes it.
services:
  graspd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: graspd:latest
    environment:
      GRASPD_TOKEN: ${GRASPD_TOKEN:?set GRASPD_TOKEN to the access token clients will send}
      GRASPD_LOG_LEVEL: ${GRASPD_LOG_LEVEL:-info}
      # 0: one worker per core the container may use.
      GRASPD_WORKERS: ${GRASPD_WORKERS:-0}
    ports:
      - "127.0.0.1:${GRASPD_HOST_PORT:-7350}:7350"
    volumes:
      - graspd-data:/var/lib/graspd
    restart: unless-stopped
    # SIGTERM lets the attempts in flight finish; a long attempt may need more than Docker's 10 s.
    stop_grace_period: 60s
    init: true

volumes:
  graspd-data:
