# Continuum in a container (docs/deploy.md). From the repository root:
#   docker build -f docker/Dockerfile -t continuum .
# Build stage: the Debian 12 packages `make deps-build` installs (the Makefile's
# list, not a copy of it), then the programs. Runtime stage: the programs, the
# Debian runtime libraries they link (found with ldd, not listed by hand),
# fastdds-tools for the discovery server, and config/.
FROM debian:bookworm AS build
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends make \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY Makefile ./
RUN make deps-build && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release \
 && cmake --build /build -j"$(nproc)" \
      --target continuum-sim continuum-agent continuum-monitor continuum-launch continuum-plan
# The Debian packages that own the shared libraries the programs load.
RUN for b in continuum-sim continuum-agent continuum-monitor continuum-launch continuum-plan; do \
      ldd "/build/bin/$b"; done \
    | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u \
    | while read -r lib; do \
        dpkg -S "$lib" 2>/dev/null || dpkg -S "$(realpath "$lib")" 2>/dev/null || echo "MISSING:$lib"; \
      done \
    | cut -d: -f1 | sort -u > /build/runtime-packages.txt \
 && cat /build/runtime-packages.txt \
 && ! grep -qx MISSING /build/runtime-packages.txt

FROM debian:bookworm-slim AS runtime
COPY --from=build /build/runtime-packages.txt /tmp/
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      $(cat /tmp/runtime-packages.txt) fastdds-tools \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
COPY --from=build /build/bin/continuum-sim /build/bin/continuum-agent /build/bin/continuum-monitor \
     /build/bin/continuum-launch /build/bin/continuum-plan /opt/continuum/bin/
COPY config/ /opt/continuum/config/
# continuum-launch looks for its default profile here, not in the build tree.
ENV PATH=/opt/continuum/bin:$PATH CONTINUUM_CONFIG_DIR=/opt/continuum/config
# One unprivileged user in every container: Fast DDS's shared-memory files are
# only usable between processes of the same UID (docs/deploy.md), should a
# profile with SHM ever be used between containers that share an ipc namespace.
RUN useradd --uid 1000 --create-home continuum
USER continuum
WORKDIR /home/continuum
CMD ["continuum-launch", "--help"]
