# The demo's daemon (tools/demo.sh): the embedded VLP-16 scene replayed flow-controlled over
# loopback DDS, read reliably so that no scan is lost and the result equals stlio-run's.
sensor: ../sensors/vlp16.yaml
dds:
  domain: 42
  input_reliability: reliable
  input_depth: 1000
