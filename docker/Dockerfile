# Continuum in a container (docs/deploy.md). From the repository root, the
# user's build, everything from source (BuildKit picks the stages it needs):
#   DOCKER_BUILDKIT=1 docker build -f docker/Dockerfile -t continuum .
# The fast path reuses a host build on Debian 12 (the `docker` tests use it):
#   docker/stage-host-build build build/docker-context
#   DOCKER_BUILDKIT=1 docker build -f docker/Dockerfile --build-arg CONTINUUM_BUILD=host \
#     -t continuum build/docker-context
# build-source: the Debian 12 packages `make deps-build` installs (the Makefile's
# list, not a copy of it), then the programs. build-host: the staged programs.
# runtime: the programs, the Debian runtime libraries they link (found with
# docker/runtime-packages, not listed by hand), fastdds-tools for the discovery
# server, and config/.
ARG CONTINUUM_BUILD=source

FROM debian:bookworm AS build-source
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends make \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY Makefile ./
RUN make deps-build && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release \
 && cmake --build /build -j"$(nproc)" \
      --target continuum-sim continuum-agent continuum-monitor continuum-launch continuum-plan \
 && cd /build/bin \
 && /src/docker/runtime-packages ./continuum-sim ./continuum-agent ./continuum-monitor \
      ./continuum-launch ./continuum-plan > /build/runtime-packages.txt \
 && cat /build/runtime-packages.txt

FROM scratch AS build-host
COPY bin/ /build/bin/
COPY runtime-packages.txt /build/

FROM build-${CONTINUUM_BUILD} AS build

FROM debian:bookworm-slim AS runtime
COPY --from=build /build/runtime-packages.txt /tmp/
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      $(cat /tmp/runtime-packages.txt) fastdds-tools \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --uid 1000 --create-home continuum
COPY --from=build /build/bin/continuum-sim /build/bin/continuum-agent /build/bin/continuum-monitor \
     /build/bin/continuum-launch /build/bin/continuum-plan /opt/continuum/bin/
COPY config/ /opt/continuum/config/
# continuum-launch looks for its default profile here, not in the build tree.
ENV PATH=/opt/continuum/bin:$PATH CONTINUUM_CONFIG_DIR=/opt/continuum/config
# One unprivileged user in every container: Fast DDS's shared-memory files are
# only usable between processes of the same UID (docs/deploy.md), should a
# profile with SHM ever be used between containers that share an ipc namespace.
USER continuum
WORKDIR /home/continuum
CMD ["continuum-launch", "--help"]
