# syntax=docker/dockerfile:1
# octosim in a container:  docker build -t octosim . && docker run -p 8080:8080 octosim
#
# Two stages. The build stage installs and builds with the project's own scripts, the same steps
# as ./scripts/run.sh (scripts/install-deps.sh build, then scripts/build.sh); the runtime stage
# holds only the binary, web/, lessons/, the db/ migrations and the runtime libraries. Every RUN line calls
# a committed script: tests/slow/docker_steps_test.sh replays these lines in a Debian 12 tree
# made with mmdebstrap, so they are checked where no Docker engine runs.

FROM debian:bookworm AS build
WORKDIR /src
COPY scripts/ scripts/
RUN scripts/install-deps.sh build
COPY . .
RUN --mount=type=cache,target=/root/.cache/ccache OCTOSIM_TARGETS=octosim scripts/build.sh /src/build
RUN scripts/stage-install.sh /src/build /opt/octosim

FROM debian:bookworm-slim AS runtime
COPY scripts/install-deps.sh scripts/create-user.sh /opt/octosim-setup/
RUN OCTOSIM_APT_CLEAN=1 /opt/octosim-setup/install-deps.sh runtime
RUN /opt/octosim-setup/create-user.sh octosim /data 10001
COPY --from=build /opt/octosim /opt/octosim
# Every `octosim serve` flag also reads its variable (OCTOSIM_PORT, OCTOSIM_WORKERS,
# OCTOSIM_TOKEN, OCTOSIM_ALLOW_ORIGIN, ...): docker run -e OCTOSIM_TOKEN=secret ... or flags
# after the image name: docker run -p 8080:8080 octosim serve --token secret
ENV OCTOSIM_HOST=0.0.0.0 \
    OCTOSIM_PORT=8080 \
    OCTOSIM_DB=/data/octosim.db \
    OCTOSIM_WEB=/opt/octosim/web \
    OCTOSIM_LESSONS=/opt/octosim/lessons \
    OCTOSIM_MIGRATIONS=/opt/octosim/db
USER octosim
WORKDIR /data
VOLUME /data
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
  CMD curl -fsS "http://127.0.0.1:${OCTOSIM_PORT:-8080}/api/health" >/dev/null || exit 1
# The server drains and exits 0 on SIGTERM (docker stop).
STOPSIGNAL SIGTERM
ENTRYPOINT ["/opt/octosim/octosim"]
CMD ["serve"]
