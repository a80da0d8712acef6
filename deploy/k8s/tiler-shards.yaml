# The shards of one merian-tiler run as a Kubernetes Indexed Job
# (tiler/README.md "Batch"): pod k of `completions` runs --shard k/SHARDS
# (Kubernetes sets JOB_COMPLETION_INDEX), reading the input from and writing
# /data/work/shard-k to a ReadWriteMany volume. tiler-merge.yaml joins them.
# Set the image, the shard count (completions, parallelism, SHARDS) and the paths.
apiVersion: batch/v1
kind: Job
metadata:
  name: merian-tiler-shards
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2   # a failed share is retried alone (Kubernetes 1.29+); drop it on older clusters
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: tiler
          image: merian-tiler:latest
          env:
            - name: SHARDS
              value: "8"
            - name: INPUT
              value: /data/input/region.osm.pbf
          command: ["/bin/sh", "-c"]
          args:
            - exec merian-tiler "$INPUT" --shard "$JOB_COMPLETION_INDEX/$SHARDS" --resume --progress json -o "/data/work/shard-$JOB_COMPLETION_INDEX"
          resources:
            requests: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: merian-data
