# btftile in a container image, for Kubernetes (scripts/cluster/btftile-batch-job.yaml)
# and any other container scheduler:
#
#   docker build -t btftile:latest .
#   docker run --rm -v "$PWD/materials:/library" btftile:latest batch /library/jobs.json
#
# The build stage is a developer machine: scripts/bootstrap.sh installs the
# Debian packages it lists and builds Release. The runtime stage installs only
# the packages whose libraries the binary loads (found from the binary itself,
# so the list cannot drift from the build), plus the Vulkan drivers it loads
# at run time (lavapipe on CPU nodes; on GPU nodes the device plugin mounts
# the vendor's driver).
FROM debian:bookworm-slim AS build
WORKDIR /src
COPY . .
RUN rm -rf build build-asan \
 && scripts/bootstrap.sh --target btftile \
 && scripts/cluster/runtime-packages.sh build/bin/btftile > /runtime-packages.txt

FROM debian:bookworm-slim
COPY --from=build /runtime-packages.txt /tmp/runtime-packages.txt
# The versions are the distribution's (as on a developer machine), and the
# package list is meant to split into words.
# hadolint ignore=DL3008,SC2046
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      $(cat /tmp/runtime-packages.txt) mesa-vulkan-drivers \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --uid 1000 --create-home btftile
COPY --from=build /src/build/bin/btftile /usr/local/bin/btftile
USER 1000
# Fails the build if a library is missing.
RUN btftile --help > /dev/null
ENTRYPOINT ["btftile"]
CMD ["--help"]
