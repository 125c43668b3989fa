# One `qcar sweep` study as a Kubernetes Indexed Job: 8 pods, each running the shard of its
# completion index (0..7) into its own folder of a shared volume. When it has completed, merge
# the shards with sweep-merge-job.yaml:
#
#     kubectl apply -f deploy/kubernetes/sweep-job.yaml
#     kubectl wait --for=condition=complete --timeout=24h job/qcar-sweep
#     kubectl apply -f deploy/kubernetes/sweep-merge-job.yaml
#
# The image is deploy/Containerfile's; the volume claim `qcar-studies` (ReadWriteMany) must
# exist. To change the number of shards, change `completions`, `parallelism` and SHARDS alike.
apiVersion: batch/v1
kind: Job
metadata:
  name: qcar-sweep
  labels:
    app.kubernetes.io/name: qcar-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  # A pod that fails is retried per index; a rerun continues where its shard stopped.
  backoffLimitPerIndex: 2
  template:
    metadata:
      labels:
        app.kubernetes.io/name: qcar-sweep
    spec:
      restartPolicy: Never
      containers:
        - name: qcar
          image: qcar:latest
          env:
            - name: SHARD
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
            - name: SHARDS
              value: "8"
          command: ["/usr/local/bin/qcar"]
          args:
            - sweep
            - experiments/sweep_kb_tradeoff.toml
            - --vary
            - controller.kb=-15000:-1000:57
            - --vary
            - road.class=B,C,D
            - --jobs
            - "2"
            - --shard
            - $(SHARD)/$(SHARDS)
            - --output
            - /studies/kb_tradeoff/shard-$(SHARD)
          resources:
            requests:
              cpu: "2"
              memory: 256Mi
            limits:
              memory: 512Mi
          volumeMounts:
            - name: studies
              mountPath: /studies
      volumes:
        - name: studies
          persistentVolumeClaim:
            claimName: qcar-studies
