# The compose file's daemon: the shipped sensor config, input read RELIABLE so that a
# flow-controlled replay loses nothing (daemon/README.md).
sensor: /etc/stlio/sensors/vlp16.yaml
dds:
  domain: 0
  input_reliability: reliable
  input_depth: 1000
