# `hstsim serve` on several pods behind one Ingress (ingress-nginx), each session's traffic on the
# pod that holds it. A session lives in the memory of the process that created it, and which pod
# creates it is the Ingress's choice (POST /api/sessions goes to any pod), so the id names its
# pod: every pod passes its own name as --instance (HSTSIM_INSTANCE, from the downward API), its
# ids are POD-<32 hex>, and the Ingress sends /s/POD-... to that pod's own Service. A StatefulSet,
# because its pods' names are stable (hstsim-0, hstsim-1, hstsim-2) and so can be written into
# the Ingress; a Deployment's random pod names could not.
#
#   requests                                            go to
#   /s/hstsim-K-<hex>/... (REST, page, /ws, /foxglove)  Service hstsim-K: pod K only
#   DELETE /api/sessions/hstsim-K-<hex>                 Service hstsim-K: pod K only
#   anything else (POST /api/sessions, the page at /,   Service hstsim: any ready pod, the
#   its files, /api/health)                             next one when a pod is down or full (429)
#
# Served at the site's root (no --base-path). The same scheme with a plain nginx, and its
# reasons: docker/nginx/hstsim-sessions.conf.
#
# Limits, as they are:
#   - A pod that stops (a crash, an eviction, a rolling update) ends its sessions: its Service has
#     no ready endpoint meanwhile (503), and the new pod of the same name holds none of the old
#     ones (404). The others' sessions are untouched.
#   - Capacity is per pod (--max-sessions, 64 by default). GET /api/sessions, /api/health and
#     /metrics answer for the one pod that serves the request: ask each pod (its DNS name under
#     the headless Service); its /metrics holds its hstsim_sessions_* figures.
#   - More replicas need a Service and two Ingress paths per new pod below.
#
# TLS: the Ingress expects a Secret hstsim-tls for hstsim.example.org
#   kubectl create secret tls hstsim-tls --cert=hstsim.example.org.pem --key=hstsim.example.org.key
#
# tests/k8s/k8s_manifests.test.mjs validates these objects, runs the container's command line
# here with the real hstsim as pod hstsim-1 would, and checks the Ingress's paths on its ids.

# The StatefulSet's governing Service (headless): stable DNS names for the pods,
# hstsim-K.hstsim-pods.NAMESPACE.svc, to reach each one by itself.
apiVersion: v1
kind: Service
metadata:
  name: hstsim-pods
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
  ports:
    - name: http
      port: 8080
      targetPort: http
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: hstsim
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
spec:
  serviceName: hstsim-pods
  replicas: 3
  # The pods share nothing: start and replace them all at once, not one after another.
  podManagementPolicy: Parallel
  selector:
    matchLabels:
      app.kubernetes.io/name: hstsim
      app.kubernetes.io/component: serve
  template:
    metadata:
      labels:
        app.kubernetes.io/name: hstsim
        app.kubernetes.io/component: serve
    spec:
      # The image's user hstsim (uid and gid 10001); serve writes no files.
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
      # hstsim closes its WebSocket clients with close frames on SIGTERM and exits.
      terminationGracePeriodSeconds: 30
      containers:
        - name: serve
          image: hstsim:latest
          imagePullPolicy: IfNotPresent
          command: ["hstsim"]
          # All interfaces of the pod (IPv4; "::" on an IPv6 pod network), or the Ingress
          # controller could not reach it. The Ingress's host name passes the Host check
          # (--allow-host, on any port); the pod's IP, which the kubelet's probes send as Host,
          # passes as any IP literal does on a server bound to all interfaces. No root session:
          # each pod's would be another run, and the round robin would show a browser one, then
          # another.
          args: ["serve", "--bind", "0.0.0.0", "--port", "8080", "--no-root-session",
                 "--allow-host", "hstsim.example.org"]
          env:
            # The pod's own name (hstsim-0, ...): the first part of every session id it makes.
            - name: HSTSIM_INSTANCE
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
          ports:
            - name: http
              containerPort: 8080
          # /api/health is the server's own, answered without a root session too. Ready: the
          # Services send it requests; live: the kubelet restarts it otherwise (its sessions end).
          readinessProbe:
            httpGet:
              path: /api/health
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /api/health
              port: http
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          # Each session is a run of its own; memory grows with the sessions open (at most
          # --max-sessions).
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
---
# One Service per pod, for its sessions: the pod-name label is set by the StatefulSet controller.
apiVersion: v1
kind: Service
metadata:
  name: hstsim-0
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
spec:
  selector:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
    statefulset.kubernetes.io/pod-name: hstsim-0
  ports:
    - name: http
      port: 8080
      targetPort: http
---
apiVersion: v1
kind: Service
metadata:
  name: hstsim-1
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
spec:
  selector:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
    statefulset.kubernetes.io/pod-name: hstsim-1
  ports:
    - name: http
      port: 8080
      targetPort: http
---
apiVersion: v1
kind: Service
metadata:
  name: hstsim-2
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
spec:
  selector:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
    statefulset.kubernetes.io/pod-name: hstsim-2
  ports:
    - name: http
      port: 8080
      targetPort: http
---
# Every pod, for the requests that belong to no session.
apiVersion: v1
kind: Service
metadata:
  name: hstsim
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
spec:
  selector:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
  ports:
    - name: http
      port: 8080
      targetPort: http
---
# A session's requests, on its pod. ingress-nginx reads these paths as regular expressions
# (use-regex, which then holds for every path of this host), anchored at the start and
# case-insensitive, and tries the longer paths first, so these come before the other Ingress's
# "/". Not retried elsewhere: a pod's Service has that one pod, and a command is not sent twice.
# The WebSockets (/s/ID/ws, /s/ID/foxglove) pass as ingress-nginx passes any upgrade; the timeouts,
# far beyond its 60 s default, keep a quiet stream (a paused run) or a slow viewer open. hstsim
# pings idle connections itself and closes those silent for 30 s.
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: hstsim-sessions
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
  annotations:
    nginx.ingress.kubernetes.io/use-regex: "true"
    nginx.ingress.kubernetes.io/proxy-read-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-buffering: "off"
    # hstsim refuses bodies over 1 MiB with its own JSON error: the proxy's limit sits above it.
    nginx.ingress.kubernetes.io/proxy-body-size: 2m
spec:
  ingressClassName: nginx
  tls:
    - hosts: [hstsim.example.org]
      secretName: hstsim-tls
  rules:
    - host: hstsim.example.org
      http:
        paths:
          - path: /s/hstsim-0-[0-9a-f]{32}(/|$)
            pathType: ImplementationSpecific
            backend:
              service: {name: hstsim-0, port: {name: http}}
          - path: /api/sessions/hstsim-0-[0-9a-f]{32}$
            pathType: ImplementationSpecific
            backend:
              service: {name: hstsim-0, port: {name: http}}
          - path: /s/hstsim-1-[0-9a-f]{32}(/|$)
            pathType: ImplementationSpecific
            backend:
              service: {name: hstsim-1, port: {name: http}}
          - path: /api/sessions/hstsim-1-[0-9a-f]{32}$
            pathType: ImplementationSpecific
            backend:
              service: {name: hstsim-1, port: {name: http}}
          - path: /s/hstsim-2-[0-9a-f]{32}(/|$)
            pathType: ImplementationSpecific
            backend:
              service: {name: hstsim-2, port: {name: http}}
          - path: /api/sessions/hstsim-2-[0-9a-f]{32}$
            pathType: ImplementationSpecific
            backend:
              service: {name: hstsim-2, port: {name: http}}
---
# The rest, on any pod. Retried on the next pod when one refuses the connection, times out or is
# full (429), the POST that creates a session included (non_idempotent): a 429 created nothing,
# and a pod that failed mid-request has at worst made a session nobody got the token of, which
# ends with it or expires. A session's commands never come here.
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: hstsim
  labels:
    app.kubernetes.io/name: hstsim
    app.kubernetes.io/component: serve
  annotations:
    nginx.ingress.kubernetes.io/use-regex: "true"
    nginx.ingress.kubernetes.io/proxy-next-upstream: error timeout http_429 non_idempotent
    nginx.ingress.kubernetes.io/proxy-next-upstream-tries: "3"
    nginx.ingress.kubernetes.io/proxy-body-size: 2m
spec:
  ingressClassName: nginx
  tls:
    - hosts: [hstsim.example.org]
      secretName: hstsim-tls
  rules:
    - host: hstsim.example.org
      http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service: {name: hstsim, port: {name: http}}
