# deploy/k8s/merge-job.yaml — after graze-campaign completes: merge the
# shards' stores and write the report on the shared volume. A shard whose
# store is missing or incomplete is named in the report.
apiVersion: batch/v1
kind: Job
metadata:
  name: graze-merge
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: graze
          image: graze:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              rm -f /campaign/campaign.db /campaign/campaign.db-wal /campaign/campaign.db-shm &&
              /graze/build/bin/graze merge /campaign/shard-*.db --into /campaign/campaign.db &&
              exec /graze/build/bin/graze report /campaign/campaign.db --html /campaign/report.html
              --md /campaign/report.md --json /campaign/report.json
          volumeMounts:
            - {name: campaign, mountPath: /campaign}
      volumes:
        - name: campaign
          persistentVolumeClaim: {claimName: graze-campaign}
