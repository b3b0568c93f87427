# sweep-merge.yaml — merges the shards sweep-shards.yaml wrote (after that Job is complete)
# into /data/sweep/records.jsonl, byte for byte the records of the unsharded
# `graspd sweep --paper --seed 1`. Refuses, and writes nothing, when a shard is missing,
# unfinished, doubled or of another configuration (see its log: kubectl logs job/graspd-sweep-merge).
apiVersion: batch/v1
kind: Job
metadata:
  name: graspd-sweep-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      securityContext:
        fsGroup: 10001
      containers:
        - name: graspd
          image: graspd:latest
          args:
            - merge
            - /data/sweep/shards
            - --out
            - /data/sweep/records.jsonl
          volumeMounts:
            - name: runs
              mountPath: /data
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: graspd-runs
