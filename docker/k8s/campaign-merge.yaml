# The merge of the shards into /results/merged (results.csv, summary.json, worst/, plots/,
# campaign.json: the files of the unsharded campaign). Kubernetes has no dependency between
# Jobs: apply it once the shards' Job is complete,
#   kubectl wait --for=condition=complete --timeout=24h job/hstsim-campaign && kubectl apply -f campaign-merge.yaml
# (batch-merge refuses, naming what is missing, if a shard is absent or unfinished).
apiVersion: batch/v1
kind: Job
metadata:
  name: hstsim-campaign-merge
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: campaign-merge
spec:
  completions: 1
  backoffLimit: 2
  template:
    metadata:
      labels:
        app.kubernetes.io/name: hstsim
        app.kubernetes.io/component: campaign-merge
    spec:
      restartPolicy: Never
      # The image runs as its user hstsim (uid and gid 10001); fsGroup makes the volume writable to it.
      securityContext:
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: merge
          image: hstsim:latest
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - exec hstsim batch-merge /results/shard-* --out /results/merged
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: hstsim-results
