# syntax=docker/dockerfile:1
#
# metrodyn: build the release binary, run `metrodyn serve` with the database on a volume.
#
#   docker build -t metrodyn .
#   docker run --rm -p 8080:8080 -v metrodyn-data:/data metrodyn
#
# The build step is the command CI runs (`cargo build --release --locked`, .ci/run), so the
# image holds the binary CI starts and probes. docker-compose.yml runs several nodes on
# PostgreSQL with this image.
#
# Nothing is fetched at run time: Swagger UI is compiled into the binary (vendored).

# ---- build ---------------------------------------------------------------------------
# The toolchain the repository is developed with (edition 2024; utoipa 6 needs 1.88+).
FROM rust:1.95-bookworm AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock build.rs ./
COPY src src
COPY migrations migrations
# The dashboard is embedded in the binary (include_str!), so its assets are build inputs.
COPY assets assets
COPY benches benches
# Cache mounts keep the registry and the dependency builds between image builds; the
# binary is copied out because the target directory is not part of the image layer.
RUN --mount=type=cache,target=/usr/local/cargo/registry \
    --mount=type=cache,target=/src/target \
    cargo build --release --locked --bin metrodyn \
    && install -D target/release/metrodyn /out/metrodyn

# ---- run -----------------------------------------------------------------------------
# The same Debian release as the build image, so the glibc the binary links against is
# there. SQLite is compiled into the binary; nothing else is needed.
FROM debian:bookworm-slim AS runtime
# curl only for the HEALTHCHECK below (the image has no other HTTP client).
RUN apt-get update \
    && apt-get install -y --no-install-recommends curl ca-certificates \
    && rm -rf /var/lib/apt/lists/*
RUN groupadd --system --gid 10001 metrodyn \
    && useradd --system --uid 10001 --gid metrodyn --home-dir /data --shell /usr/sbin/nologin metrodyn \
    && mkdir -p /data \
    && chown metrodyn:metrodyn /data
COPY --from=build /out/metrodyn /usr/local/bin/metrodyn
USER metrodyn
# The database (and its -wal/-shm files) lives here; a new named volume inherits the
# directory's owner.
VOLUME /data
ENV RUST_LOG=info
EXPOSE 8080
# /healthz answers while the process serves HTTP. A worker-only container (`metrodyn worker`)
# serves it on its own --bind: set METRODYN_HEALTH_URL to that address (docker-compose.yml
# does).
ENV METRODYN_HEALTH_URL=http://127.0.0.1:8080/healthz
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD curl -fsS "$METRODYN_HEALTH_URL" >/dev/null || exit 1
# Exec form: metrodyn is PID 1 and receives SIGTERM from `docker stop` directly; it stops
# accepting, lets running pieces finish and closes the database.
ENTRYPOINT ["metrodyn"]
CMD ["serve", "--bind", "0.0.0.0:8080", "--database", "/data/metrodyn.db"]
