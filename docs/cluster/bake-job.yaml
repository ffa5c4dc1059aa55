# Bakes a library of assets on Kubernetes: an Indexed Job of N shards (`boxcast bake LIB/ --shard K/N`,
# K = JOB_COMPLETION_INDEX + 1, the index counting from 0 and the shard from 1), then a Job that joins
# their indexes into /packs/index.json (`boxcast index merge`). Kubernetes runs no Job after another,
# so the merge is applied once the bake is complete (README.md beside this):
#
#   kubectl apply -f bake-job.yaml -l boxcast/step=bake
#   kubectl wait --for=condition=complete --timeout=6h job/boxcast-bake
#   kubectl apply -f bake-job.yaml -l boxcast/step=merge
#
# The library and the packs are two volumes every pod mounts at the same paths (the index records
# each asset's absolute path); the packs' one is written by every shard at once (ReadWriteMany).
# N is in three places: completions, parallelism (or fewer) and SHARDS in both Jobs.
apiVersion: batch/v1
kind: Job
metadata:
  name: boxcast-bake
  labels:
    boxcast/step: bake
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2  # Kubernetes 1.29+: a shard is retried on its own (else use backoffLimit)
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: bake
          image: registry.example.com/boxcast:latest
          env:
            - name: SHARDS
              value: "16"
          command: ["/bin/sh", "-c"]
          args:
            - exec boxcast bake /library/ --shard "$((JOB_COMPLETION_INDEX + 1))/$SHARDS" -o /packs/
          resources:
            requests: {cpu: "8", memory: 16Gi}
            limits: {cpu: "8", memory: 16Gi}
          volumeMounts:
            - {name: library, mountPath: /library, readOnly: true}
            - {name: packs, mountPath: /packs}
      volumes:
        - name: library
          persistentVolumeClaim: {claimName: boxcast-library, readOnly: true}
        - name: packs
          persistentVolumeClaim: {claimName: boxcast-packs}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: boxcast-index
  labels:
    boxcast/step: merge
spec:
  backoffLimit: 0  # a missing or conflicting shard index is an error to read, not to retry
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/boxcast:latest
          env:
            - name: SHARDS
              value: "16"
          command: ["/bin/sh", "-c"]
          args:
            - |
              set --
              k=1
              while [ "$k" -le "$SHARDS" ]; do set -- "$@" "/packs/index.shard-$k-of-$SHARDS.json"; k=$((k + 1)); done
              exec boxcast index merge "$@" -o /packs/index.json
          resources:
            requests: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: packs, mountPath: /packs}
      volumes:
        - name: packs
          persistentVolumeClaim: {claimName: boxcast-packs}
