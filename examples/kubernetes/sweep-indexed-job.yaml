# A sweep as a Kubernetes Indexed Job: each pod runs one shard of the plan into a shared
# volume. `ftma sweep run` reads JOB_COMPLETION_INDEX (set by Kubernetes, 0..completions-1)
# and the shard count from FTMA_SHARDS, which must equal `completions`.
#
#   kubectl apply -f examples/kubernetes/sweep-indexed-job.yaml
#   kubectl logs -l job-name=ftma-sweep --prefix     # each pod logs "shard i/n from JOB_COMPLETION_INDEX=i"
#   # then, in a pod with the volume: ftma sweep collect /runs/smoke-lr-lambda && ftma plot /runs/smoke-lr-lambda
#
# Exit codes (README, "Exit codes") drive the pod failure policy: 75 (stopped by SIGTERM on
# eviction or preemption, state saved) is retried and the retry continues where it stopped;
# 2 (usage) and 3 (bad config) fail the index at once instead of retrying a spec that cannot run.
apiVersion: batch/v1
kind: Job
metadata:
  name: ftma-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 4
  backoffLimitPerIndex: 3
  maxFailedIndexes: 2
  podFailurePolicy:
    rules:
      - action: FailIndex
        onExitCodes:
          containerName: ftma
          operator: In
          values: [2, 3]
      - action: Ignore            # eviction/preemption: does not count against the backoff limit
        onPodConditions:
          - type: DisruptionTarget
  template:
    spec:
      restartPolicy: Never
      # SIGTERM first, then SIGKILL after this grace period: long enough to finish a trial
      # and save the state of the members in progress.
      terminationGracePeriodSeconds: 120
      containers:
        - name: ftma
          # The image the repository's Containerfile builds (`podman build -t ftma -f Containerfile .`,
          # then push it where the cluster pulls from): the binary holds the project's aircraft
          # and presets, so the embedded spec `sweeps/smoke-lr-lambda` runs with no files; the
          # image's jsbsim package provides JSBSim's own aircraft. A spec of your own: mount it
          # and give its path instead.
          image: ghcr.io/example/ftma:latest
          command: ["ftma", "sweep", "run", "sweeps/smoke-lr-lambda", "--out", "/runs/smoke-lr-lambda", "--threads", "4"]
          env:
            - name: FTMA_SHARDS
              value: "8"                       # = completions
            - name: FTMA_LOG_FORMAT
              value: json                      # one JSON object per log line, for the cluster's log collector
          resources:
            requests: { cpu: "4", memory: 2Gi }
            limits: { cpu: "4", memory: 4Gi }
          volumeMounts:
            - { name: runs, mountPath: /runs }
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: ftma-runs               # ReadWriteMany: every pod writes its members' directories
