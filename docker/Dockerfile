# graspd's container image: the server with its command-line clients, on Debian bookworm.
#
#   docker build -f docker/Dockerfile -t graspd .        (from the repository's root)
#   GRASPD_TOKEN=$(openssl rand -hex 16) docker compose -f docker/compose.yaml up -d
#
# Two stages. `build` runs the project's own set-up script in its image profile (the build
# packages, the programs only) and installs into /opt/graspd; it also records which Debian
# packages the installed programs load (runtime_packages.sh), so the runtime stage installs
# exactly those and no list here can drift from the code. The runtime stage is bookworm-slim
# with those libraries, the binaries, the PCL baselines module and the stock models, and runs
# the server as an unprivileged user on a data volume. Not in the image: Chromium (the
# experiment report's PNG copies of its SVG plots; the report says so), the tests, the Python
# client (pure Python, clients/python, runs on the user's machine).
#
# docker/prove_in_chroot.py runs these instructions in debootstrap chroots where no Docker
# engine is available (README, "The container image").

FROM debian:bookworm AS build
COPY . /src
WORKDIR /src
RUN SETUP_PROFILE=image ./setup.sh \
 && cmake --install build --prefix /opt/graspd --strip \
 && docker/runtime_packages.sh /opt/graspd > /opt/graspd/share/graspd/runtime-packages.txt

FROM debian:bookworm-slim
COPY --from=build /opt/graspd /usr/local
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive xargs -a /usr/local/share/graspd/runtime-packages.txt \
      apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* \
 && groupadd --gid 10001 graspd \
 && useradd --no-log-init --uid 10001 --gid graspd --home-dir /var/lib/graspd --create-home \
      --shell /usr/sbin/nologin graspd
USER graspd
WORKDIR /var/lib/graspd
# The store, the descriptor cache, job outputs and server.json; keep it on a named volume.
VOLUME /var/lib/graspd
# Reachable from outside the container, so the server demands a token: start the container
# with GRASPD_TOKEN set (compose.yaml refuses to start without one). Without it `graspd serve`
# exits at once with "--bind 0.0.0.0 needs --token".
ENV GRASPD_DATA_DIR=/var/lib/graspd \
    GRASPD_BIND=0.0.0.0 \
    GRASPD_PORT=7350 \
    GRASPD_UNIX_SOCKET=/var/lib/graspd/graspd.sock
EXPOSE 7350
# server.health through the Unix socket (server.json names it); exit 0 only when it answers.
HEALTHCHECK --interval=30s --timeout=10s --start-period=20s --retries=3 \
  CMD ["graspctl", "--data-dir", "/var/lib/graspd", "--timeout", "8", "health"]
# SIGTERM (docker stop) finishes the attempts in flight and keeps every finished result.
STOPSIGNAL SIGTERM
ENTRYPOINT ["graspd"]
CMD ["serve"]
