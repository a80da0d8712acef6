# The merge of tiler-shards.yaml, as a second Job: start it once the shards
# have completed, e.g.
#   kubectl apply -f tiler-shards.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/merian-tiler-shards
#   kubectl apply -f tiler-merge.yaml
# It refuses (exit 111 / 112) an incomplete set of shards or a corrupt one.
apiVersion: batch/v1
kind: Job
metadata:
  name: merian-tiler-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: merian-tiler:latest
          env:
            - name: SHARDS
              value: "8"
          command: ["/bin/sh", "-c"]
          args:
            - |
              dirs=""; i=0
              while [ "$i" -lt "$SHARDS" ]; do dirs="$dirs /data/work/shard-$i"; i=$((i + 1)); done
              exec merian-tiler merge /data/tiles $dirs
          resources:
            requests: {cpu: "1", memory: 1Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: merian-data
