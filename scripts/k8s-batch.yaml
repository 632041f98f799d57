# A Kubernetes Indexed Job running a batch in 4 slices, one pod each: the pod's shard is
# JOB_COMPLETION_INDEX (set by Kubernetes) of LIBRARIAN_SHARD_COUNT (keep it equal to
# completions). The image holds the built `librarian` and the scenes; /results is a volume
# the slices share. Then: librarian merge /results/shard-*.jsonl --out all.jsonl
apiVersion: batch/v1
kind: Job
metadata:
  name: librarian-batch
spec:
  completions: 4
  parallelism: 4
  completionMode: Indexed
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: batch
          image: librarian:latest
          command: ["/bin/sh", "-c"]
          args:
            - librarian batch --suite /opt/librarian/suite.yaml --resume --out /results/shard-${JOB_COMPLETION_INDEX}.jsonl
          env:
            - name: LIBRARIAN_SHARD_COUNT
              value: "4"
          resources:
            requests: {cpu: "1", memory: 2Gi}
          volumeMounts:
            - {name: results, mountPath: /results}
      volumes:
        - name: results
          persistentVolumeClaim: {claimName: librarian-results}
