# The campaign's shards as one Indexed Job: pod k of `completions` gets JOB_COMPLETION_INDEX=k
# and runs `hstsim batch --shard k/SHARDS` into /results/shard-k. A pod that finds its shard
# directory there already (a retry after an eviction or a failure) resumes it: no finished
# sample is run twice. hstsim stops cleanly on the SIGTERM of a pod's termination, keeping its
# rows. SHARDS must equal `completions`.
#
# The campaign file comes from a ConfigMap:
#   kubectl create configmap hstsim-campaign --from-file=campaign.json=assets/campaigns/paper-case2-faults.json
apiVersion: batch/v1
kind: Job
metadata:
  name: hstsim-campaign
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: campaign-shard
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8
  template:
    metadata:
      labels:
        app.kubernetes.io/name: hstsim
        app.kubernetes.io/component: campaign-shard
    spec:
      restartPolicy: Never
      # The image runs as its user hstsim (uid and gid 10001); fsGroup makes the volume writable to it.
      securityContext:
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      # Time for hstsim to write its last rows after SIGTERM.
      terminationGracePeriodSeconds: 60
      containers:
        - name: shard
          image: hstsim:latest
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -e
              dir=/results/shard-$JOB_COMPLETION_INDEX
              if [ -f "$dir/campaign.json" ]; then
                exec hstsim batch --quiet --resume "$dir" --jobs "$HSTSIM_JOBS"
              fi
              exec hstsim batch --quiet --spec /campaign/campaign.json --shard "$JOB_COMPLETION_INDEX/$SHARDS" \
                --jobs "$HSTSIM_JOBS" --out "$dir"
          env:
            - name: SHARDS
              value: "4"
            # The worker threads: a CPU limit is a quota, not a cpuset, so hstsim cannot see it.
            - name: HSTSIM_JOBS
              value: "2"
          resources:
            requests:
              cpu: "2"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 512Mi
          volumeMounts:
            - name: results
              mountPath: /results
            - name: campaign
              mountPath: /campaign
              readOnly: true
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: hstsim-results
        - name: campaign
          configMap:
            name: hstsim-campaign
