# nashgrid under Docker Compose: two nashgridd replicas on ports 8080 and 8081, hardened and
# health-checked, sharing their jobs (queue, progress, results) through one Redis.
#   docker compose -f docker/compose.yaml up --build
services:
  nashgridd:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: nashgrid:latest
    # Two replicas, each published on its own host port; a job submitted to one is answered by both.
    ports:
      - "8080-8081:8080"
    depends_on:
      redis:
        condition: service_healthy
    environment:
      # The shared job store: any replica takes and answers any job; a replica that dies mid-job
      # has it run again by the other after the claim timeout.
      NASHGRID_JOB_STORE: "redis://redis:6379/0"
      NASHGRID_JOB_CLAIM_TIMEOUT: "30"
      NASHGRID_WORKERS: "2"
      NASHGRID_QUEUE: "64"
      NASHGRID_MAX_BODY: "8388608"
      NASHGRID_DEFAULT_TIME_LIMIT: "10"
      # Below the drain bound, so a solve started just before SIGTERM still finishes.
      NASHGRID_MAX_TIME_LIMIT: "25"
      NASHGRID_SHUTDOWN_GRACE: "30"
      NASHGRID_LOG_LEVEL: "info"
    healthcheck:
      test: ["CMD", "nashgridd", "--healthcheck"]
      interval: 10s
      timeout: 3s
      retries: 3
      start_period: 5s
    restart: unless-stopped
    # Longer than --shutdown-grace so in-flight solves finish before the engine kills the process.
    stop_signal: SIGTERM
    stop_grace_period: 40s
    read_only: true
    tmpfs:
      - /tmp:size=16m,mode=1777
    user: "10001:10001"
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    init: false  # tini is already PID 1 in the image
    pids_limit: 256
    deploy:
      replicas: 2
      resources:
        limits:
          cpus: "2.0"
          memory: 1g
        reservations:
          cpus: "0.5"
          memory: 128m
  # The job store. No snapshots: jobs are working state kept for --job-retention, not an archive
  # (enable --appendonly yes with a volume to keep them across a Redis restart). noeviction: a
  # full Redis refuses writes (the daemons answer 503) rather than dropping jobs silently.
  redis:
    image: redis:7.0-bookworm
    command: ["redis-server", "--save", "", "--appendonly", "no", "--maxmemory", "512mb",
              "--maxmemory-policy", "noeviction"]
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 5
      start_period: 5s
    restart: unless-stopped
    read_only: true
    tmpfs:
      - /data:size=16m,mode=0777
    user: "999:999"
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    deploy:
      resources:
        limits:
          cpus: "1.0"
          memory: 640m
