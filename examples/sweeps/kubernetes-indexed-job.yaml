# A sweep of 1600 runs as a Kubernetes Indexed Job of 16 shards. Each pod gets its index in
# JOB_COMPLETION_INDEX (0..15), runs shard index+1 of 16 into the shared volume, and resumes
# from its part file when the pod is restarted. When the Job completes:
#   esc sweep merge /sweeps/noise/shard-* --out /sweeps/noise
# (for example in a pod that mounts the same volume).
apiVersion: batch/v1
kind: Job
metadata:
  name: esc-sweep-noise
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: esc
          image: ghcr.io/example/esc:latest   # an image with the `esc` binary on its PATH
          resources:
            requests:
              cpu: "4"
          command: ["/bin/sh", "-c"]
          args:
            - >-
              esc sweep --preset noise-low --set sim.t_end=20 --seeds 1600 --threads 4
              --shard "$((JOB_COMPLETION_INDEX + 1))/16"
              --out "/sweeps/noise/shard-$((JOB_COMPLETION_INDEX + 1))"
          volumeMounts:
            - name: sweeps
              mountPath: /sweeps
      volumes:
        - name: sweeps
          persistentVolumeClaim:
            claimName: esc-sweeps
