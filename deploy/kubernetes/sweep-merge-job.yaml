# The merge of the shards of sweep-job.yaml into /studies/kb_tradeoff/merged (runs.csv and
# runs.parquet, the rows of the unsharded study). Apply when job/qcar-sweep has completed.
apiVersion: batch/v1
kind: Job
metadata:
  name: qcar-sweep-merge
  labels:
    app.kubernetes.io/name: qcar-sweep
spec:
  completions: 1
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: qcar
          image: qcar:latest
          command: ["/bin/sh", "-c"]
          args:
            - exec /usr/local/bin/qcar sweep-merge /studies/kb_tradeoff/shard-* --output /studies/kb_tradeoff/merged
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
          volumeMounts:
            - name: studies
              mountPath: /studies
      volumes:
        - name: studies
          persistentVolumeClaim:
            claimName: qcar-studies
