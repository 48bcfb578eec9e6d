# geardyn workers: pull tasks from the JetStream consumer `geardyn-workers`, one task per
# compute thread. Scaled by KEDA on the consumer's lag (keda-scaledobject.yaml).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: geardyn-worker
  namespace: geardyn
  labels:
    app.kubernetes.io/name: geardyn-worker
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: geardyn-worker
  template:
    metadata:
      labels:
        app.kubernetes.io/name: geardyn-worker
    spec:
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
      # On SIGTERM a worker takes no new task and finishes those in hand for up to
      # GEARDYN_WORKER_SHUTDOWN_GRACE_S (20), then hands the rest back (redelivered at
      # once), and exits 0: the pod's grace is longer than that plus the pull expiry (2 s).
      terminationGracePeriodSeconds: 30
      containers:
        - name: worker
          image: geardyn:latest
          args: ["worker"]
          env:
            - name: GEARDYN_NATS_URL
              value: nats://nats.geardyn.svc:4222
            - name: GEARDYN_NATS_ACK_WAIT_S
              value: "30"
            - name: GEARDYN_WORKER_SHUTDOWN_GRACE_S
              value: "20"
            # As many compute threads as the CPUs requested below.
            - name: GEARDYN_THREADS
              value: "4"
            # The worker's /healthz (200 while connected to NATS), for the probes.
            - name: GEARDYN_ADDR
              value: 127.0.0.1:8080
          resources:
            requests:
              cpu: "4"
              memory: 512Mi
            limits:
              memory: 1Gi
          readinessProbe:
            exec:
              command: ["/usr/local/bin/geardyn", "healthcheck"]
            periodSeconds: 10
          livenessProbe:
            exec:
              command: ["/usr/local/bin/geardyn", "healthcheck"]
            initialDelaySeconds: 10
            periodSeconds: 20
