# geardyn distributed: NATS with JetStream, one server, N workers.
#
#   docker compose -f deploy/compose.yaml up --build --scale worker=4
#
# The server listens on localhost:8080 (anonymous, for a trial on one machine: put API keys
# in front of anything else, see the README). Independent sweeps, direct impact maps and
# parameter maps run on the workers; everything else on the server's own pool.
name: geardyn

services:
  nats:
    image: nats:2.10-alpine
    # JetStream on, its store on a volume (queued tasks survive a NATS restart).
    command: ["-js", "-sd", "/data", "-m", "8222"]
    volumes:
      - nats-data:/data
    healthcheck:
      test: ["CMD", "wget", "-q", "-O", "-", "http://localhost:8222/healthz?js-enabled-only=true"]
      interval: 5s
      timeout: 3s
      retries: 10

  server:
    build: ..
    image: geardyn:latest
    environment:
      GEARDYN_ADDR: 0.0.0.0:8080
      GEARDYN_ALLOW_ANONYMOUS: "true"
      GEARDYN_NATS_URL: nats://nats:4222
      GEARDYN_NATS_ACK_WAIT_S: "30"
      GEARDYN_NATS_LOST_TIMEOUT_S: "60"
    ports:
      - "127.0.0.1:8080:8080"
    volumes:
      - geardyn-data:/var/lib/geardyn
    depends_on:
      nats:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "/usr/local/bin/geardyn", "healthcheck"]
      interval: 10s
      timeout: 3s
      retries: 3

  worker:
    image: geardyn:latest
    command: ["worker"]
    environment:
      GEARDYN_NATS_URL: nats://nats:4222
      GEARDYN_NATS_ACK_WAIT_S: "30"
      # 0 = one compute thread per core of the container.
      GEARDYN_THREADS: "0"
      # `docker compose stop` sends SIGTERM: the tasks in hand finish (or go back to the
      # queue) within this, under the stop_grace_period below.
      GEARDYN_WORKER_SHUTDOWN_GRACE_S: "20"
    stop_grace_period: 30s
    depends_on:
      nats:
        condition: service_healthy
      server:
        condition: service_started
    deploy:
      replicas: 2
      resources:
        reservations:
          cpus: "2"
          memory: 512M

volumes:
  nats-data:
  geardyn-data:
