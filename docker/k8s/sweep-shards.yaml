# sweep-shards.yaml — the paper's sweep as a Kubernetes Indexed Job of the graspd image: pod k
# runs shard k of 4 (`graspd sweep --shard k/4`, k = the completion index) into the
# shared volume, which also keeps the convex decompositions for the pods of later runs. When the Job is complete, sweep-merge.yaml merges the shards:
#
#   kubectl apply -f sweep-shards.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/graspd-sweep-shards
#   kubectl apply -f sweep-merge.yaml
#
# A failed pod is retried (backoffLimitPerIndex) as that index alone. To run another sweep,
# change the arguments after "sweep" (--scaled for the scaled set, and more completions, with the
# same count in --shard); the merge needs only the shards. The volume claim graspd-runs must exist
# (ReadWriteMany, so every pod can write its shard). tests/k8s/manifests.py runs these
# command lines locally, index by index.
apiVersion: batch/v1
kind: Job
metadata:
  name: graspd-sweep-shards
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 2
  maxFailedIndexes: 4
  template:
    spec:
      restartPolicy: Never
      securityContext:
        fsGroup: 10001
      containers:
        - name: graspd
          image: graspd:latest
          env:
            - name: SHARD_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
          args:
            - sweep
            - --paper
            - --seed
            - "1"
            - --threads
            - "2"
            - --cache-dir
            - /data/hulls
            - --shard
            - $(SHARD_INDEX)/4
            - --out
            - /data/sweep/shards/shard-$(SHARD_INDEX).jsonl
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: runs
              mountPath: /data
      initContainers:
        - name: folders
          image: graspd:latest
          command: ["mkdir", "-p", "/data/sweep/shards", "/data/hulls"]
          volumeMounts:
            - name: runs
              mountPath: /data
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: graspd-runs
