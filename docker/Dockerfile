# stliod on Debian 12, in two stages: the build stage runs the project's own setup step and
# makes the Debian package (cmake + cpack, as tests/install proves), the runtime stage installs
# only that package and its dependencies and runs the daemon as a non-root user.
#   docker build -f docker/Dockerfile -t stlio .
#   docker run --rm --network host -v stlio-state:/var/lib/stlio stlio
# An image for CPUs older than the building one: --build-arg STLIO_ARCH=portable (README).
FROM debian:12 AS build
ARG STLIO_ARCH=auto
COPY . /src
RUN bash /src/tools/setup.sh \
 && cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
          -DSTLIO_BUILD_TESTS=OFF -DSTLIO_ARCH="$STLIO_ARCH" \
 && cmake --build /build -j "$(nproc)" \
 && cd /build && cpack -G DEB

FROM debian:12
COPY --from=build /build/stlio_*.deb /tmp/
RUN apt-get update \
 && apt-get install -y --no-install-recommends /tmp/stlio_*.deb \
 && rm -rf /var/lib/apt/lists/* /tmp/stlio_*.deb \
 && useradd --system --home-dir /var/lib/stlio --create-home --shell /usr/sbin/nologin stlio
USER stlio
WORKDIR /var/lib/stlio
# Loopback as shipped: with --network host the daemon and a replay in another container (or on
# the host) meet on lo. Mount your own /etc/stlio/cyclonedds.xml for a real interface.
ENV CYCLONEDDS_URI=file:///etc/stlio/cyclonedds.xml
VOLUME /var/lib/stlio
# SIGTERM (docker stop) drains the queues and writes the map and trajectory to the volume.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/stliod", "--state-dir", "/var/lib/stlio"]
CMD ["--config", "/etc/stlio/stliod.yaml"]
