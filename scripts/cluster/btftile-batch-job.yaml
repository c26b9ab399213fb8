# A tile-set library built by a Kubernetes Indexed Job: one pod per shard,
# all writing into one library folder on a ReadWriteMany volume.
#
#   docker build -t registry.example.com/btftile:latest . && docker push ...
#   kubectl apply -f scripts/cluster/btftile-batch-job.yaml   # after editing image and storage
#   (copy jobs.json and the input scans into the volume, e.g. with kubectl cp into a pod that mounts it)
#   kubectl exec <any pod mounting the volume> -- btftile batch /library/jobs.json --status
#
# Each pod runs `btftile batch` on the jobs whose name hashes to its shard:
# JOB_COMPLETION_INDEX (set by Kubernetes) of --shard-count, which must equal
# spec.completions. Pods may run in any order and be evicted, preempted or
# killed: each step runs under a lease in <library>/.leases and finished steps
# are never redone, so a replacement pod picks up where its predecessor
# stopped (after the old lease expires: --lease-seconds).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: btftile-library
spec:
  accessModes: ["ReadWriteMany"]   # NFS, CephFS, EFS, Filestore, Azure Files, ...
  # storageClassName: nfs-client
  resources:
    requests:
      storage: 50Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: btftile-batch
  labels:
    app.kubernetes.io/name: btftile-batch
spec:
  completionMode: Indexed
  completions: 4        # the number of shards: keep equal to --shard-count below
  parallelism: 4        # pods at once (may be fewer than completions)
  backoffLimitPerIndex: 3
  maxFailedIndexes: 4
  podFailurePolicy:
    rules:
      # Evictions and preemptions are not the shard's fault: retry without counting.
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
            status: "True"
  template:
    metadata:
      labels:
        app.kubernetes.io/name: btftile-batch
    spec:
      restartPolicy: Never   # a failed pod is replaced by a new one for the same index
      terminationGracePeriodSeconds: 60   # SIGTERM: btftile gives back its lease and exits
      securityContext:
        runAsUser: 1000
        runAsGroup: 1000
        fsGroup: 1000
      containers:
        - name: btftile
          image: btftile:latest
          imagePullPolicy: IfNotPresent
          args: ["batch", "/library/jobs.json", "--shard-count", "4", "--device", "cpu",
                 "--lease-seconds", "60"]
          env:
            - name: OMP_NUM_THREADS   # the steps' threads stay within the CPU limit
              valueFrom:
                resourceFieldRef:
                  resource: limits.cpu
                  divisor: "1"
          resources:
            requests:
              cpu: "4"
              memory: 8Gi
            limits:
              cpu: "4"
              memory: 8Gi
          volumeMounts:
            - name: library
              mountPath: /library
      volumes:
        - name: library
          persistentVolumeClaim:
            claimName: btftile-library
