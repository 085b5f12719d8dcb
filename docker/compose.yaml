# The daemon fed by a replay of a recording, and a recorder writing the output folder:
#   RECORDING=/path/to/folder/with/data.bag docker compose -f docker/compose.yaml up
# All three share the host's network namespace, so DDS stays on loopback as configured.
# stlio-record finishes when the daemon reports "stopping": `docker compose stop stliod` after
# the replay has exited, then the folder is in ${RECORDING}/out.
services:
  stliod:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: stlio
    network_mode: host
    volumes:
      - ./stliod-replay.yaml:/etc/stlio/stliod-replay.yaml:ro
      - stlio-state:/var/lib/stlio
    command: ["--config", "/etc/stlio/stliod-replay.yaml"]
    stop_grace_period: 60s
  record:
    image: stlio
    network_mode: host
    depends_on: [stliod]
    volumes:
      - ${RECORDING:?set RECORDING to the folder holding data.bag}:/data
    entrypoint: ["/usr/bin/stlio-record", "--out", "/data/out",
                 "--config", "/etc/stlio/sensors/vlp16.yaml"]
  replay:
    image: stlio
    network_mode: host
    depends_on: [stliod, record]
    volumes:
      - ${RECORDING}:/data:ro
    entrypoint: ["/usr/bin/stlio-replay", "/data/data.bag", "--fast", "--wait", "30", "-q"]
volumes:
  stlio-state:
