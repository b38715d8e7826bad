# deploy/k8s/campaign-job.yaml — a graze campaign as a Kubernetes Indexed Job:
# pod i of N runs shard i/N (graze run --shard auto reads JOB_COMPLETION_INDEX;
# the count is GRAZE_SHARDS, which must equal .spec.completions) into its own
# store on a shared volume, /campaign/shard-i.db. Then merge-job.yaml.
#
#   kubectl apply -f deploy/k8s/campaign-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/graze-campaign
#   kubectl apply -f deploy/k8s/merge-job.yaml
#
# The image is any Debian 12 image with graze built in it (./bootstrap.sh
# audit leaves it in build/bin/graze); the volume a ReadWriteMany claim.
apiVersion: batch/v1
kind: Job
metadata:
  name: graze-campaign
spec:
  completionMode: Indexed
  completions: 100
  parallelism: 20
  backoffLimitPerIndex: 2   # Kubernetes 1.28+; a retried pod resumes its own store
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: graze
          image: graze:latest
          env:
            - name: GRAZE_SHARDS
              value: "100"          # = completions
          command: ["/bin/sh", "-c"]
          args:
            - >-
              db=/campaign/shard-$JOB_COMPLETION_INDEX.db;
              resume=; [ -f "$db" ] && resume=--resume;
              exec /graze/build/bin/graze run --generator sphere/grazing --count 1e9 --seed 1
              --routines 'sphere/*' --chunk 100000 --shard auto --threads 2 --db "$db" $resume --quiet
          resources:
            requests: {cpu: "2", memory: "512Mi"}
          volumeMounts:
            - {name: campaign, mountPath: /campaign}
      volumes:
        - name: campaign
          persistentVolumeClaim: {claimName: graze-campaign}
