# A chauffeur sweep as a Kubernetes Indexed Job: pod I (JOB_COMPLETION_INDEX) runs shard I/N of
# the grid into its own folder of a shared volume; `chauffeur sweep merge` joins them
# afterwards (see README.md beside this file). N is `completions`; SHARDS must say the same.
apiVersion: batch/v1
kind: Job
metadata:
  name: chauffeur-sweep
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: chauffeur:latest   # an image with `chauffeur` on its PATH and the scenarios at /work
          workingDir: /work
          env:
            - name: SHARDS
              value: "16"
            - name: SWEEP
              value: scenarios/sweeps/robustness.toml
          resources:
            requests:
              cpu: "2"
          command: ["/bin/sh", "-c"]
          args:
            - exec chauffeur sweep run "$SWEEP" --jobs 2 --shard "$JOB_COMPLETION_INDEX/$SHARDS" --out "/out/shard-$JOB_COMPLETION_INDEX"
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: chauffeur-sweep-out   # ReadWriteMany: every pod writes its own folder
