# Several metrodyn nodes on one PostgreSQL database (docs/operations.md, "Several nodes").
#
#   docker compose up --build --scale worker=3
#
# - db: PostgreSQL 15, the shared queue and store (data on the volume pgdata).
# - api1, api2: HTTP-only nodes (`serve --workers 0`) on host ports 8081 and 8082; put a
#   load balancer in front of them. Either one answers for every study.
# - worker: simulation-only processes (`metrodyn worker`), one thread each unless
#   METRODYN_WORKERS says otherwise; scale to the cores you can spare. Each serves /healthz,
#   /readyz and /metrics on port 9090 (not published, so that scaled copies do not collide);
#   the image's HEALTHCHECK probes it there.
#
# Every node runs the migrations on start; they take PostgreSQL's advisory lock, so nodes
# starting together apply them once. The password is for this local demonstration only.

x-metrodyn: &metrodyn
  build: .
  image: metrodyn
  restart: unless-stopped
  environment: &metrodyn-env
    METRODYN_DATABASE: postgres://metrodyn:metrodyn@db:5432/metrodyn
    RUST_LOG: info
  depends_on:
    db:
      condition: service_healthy

services:
  db:
    image: postgres:15
    environment:
      POSTGRES_USER: metrodyn
      POSTGRES_PASSWORD: metrodyn
      POSTGRES_DB: metrodyn
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U metrodyn -d metrodyn"]
      interval: 5s
      timeout: 3s
      retries: 20

  api1:
    <<: *metrodyn
    command: ["serve", "--workers", "0", "--bind", "0.0.0.0:8080"]
    ports:
      - "8081:8080"

  api2:
    <<: *metrodyn
    command: ["serve", "--workers", "0", "--bind", "0.0.0.0:8080"]
    ports:
      - "8082:8080"

  worker:
    <<: *metrodyn
    command: ["worker", "--bind", "0.0.0.0:9090"]
    environment:
      <<: *metrodyn-env
      METRODYN_HEALTH_URL: http://127.0.0.1:9090/healthz
      # Threads per worker container. Without it each container runs one per core of the
      # host, so `--scale worker=3` on one machine would run three simulations per core.
      METRODYN_WORKERS: ${METRODYN_WORKERS:-1}
    # SIGTERM lets the running pieces finish; give them time before SIGKILL.
    stop_grace_period: 60s

volumes:
  pgdata:
