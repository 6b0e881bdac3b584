# The volume the shards write to and the merge reads: every pod of the campaign mounts it at
# /results. ReadWriteMany so that shards on different nodes share it (NFS, CephFS, a cloud file
# store); on a single-node cluster ReadWriteOnce works as well.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: hstsim-results
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: campaign
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
