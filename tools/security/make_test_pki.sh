#!/usr/bin/env bash
# A TEST public-key infrastructure for DDS Security (OMG DDS Security 1.1, Cyclone DDS 0.10's
# built-in plugins) and one secure loopback Cyclone config per participant: stliod, replay
# (stlio-replay) and client (stlio-record, viewers). docs/security.md explains the files.
# FOR TESTS ONLY: the CA keys lie next to everything else, unencrypted.
#
# Usage: make_test_pki.sh OUTDIR [PLUGIN_DIR]
#   PLUGIN_DIR: the folder holding libdds_security_{auth,ac,crypto}.so; default
#   $STLIO_DDS_SECURITY_PLUGINS if set, else Debian's /usr/lib/x86_64-linux-gnu/libddsc0debian.
# Only openssl is used. Every participant's CYCLONEDDS_URI=file://OUTDIR/NAME/cyclonedds.xml.
set -euo pipefail

usage() {
  echo "usage: $0 OUTDIR [PLUGIN_DIR]" >&2
  exit 2
}
[[ $# -ge 1 && $# -le 2 ]] || usage
here=$(cd "$(dirname "$0")/../.." && pwd)
base_config="$here/config/cyclonedds-loopback.xml"
plugins=${2:-${STLIO_DDS_SECURITY_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}}

# The paths go into XML and file: URIs unescaped: refuse the characters that would break them.
check_path() {
  if [[ $1 =~ [\&\<\>\"\',] ]]; then
    echo "$0: '$1' has a character that cannot go into the XML (& < > \" ' ,)" >&2
    exit 2
  fi
}
check_path "$1"
check_path "$plugins"
for lib in auth ac crypto; do
  if [[ ! -f $plugins/libdds_security_$lib.so ]]; then
    echo "$0: no $plugins/libdds_security_$lib.so: pass the folder of your Cyclone DDS's" \
      "security plugins (Debian: package libddsc0debian)" >&2
    exit 1
  fi
done
# The secure configs are the loopback one plus <Security>: it must still be loopback only.
if ! grep -q '<NetworkInterface name="lo"/>' "$base_config" ||
  ! grep -q '<AllowMulticast>false</AllowMulticast>' "$base_config" ||
  ! grep -q '<Peer Address="127.0.0.1"/>' "$base_config"; then
  echo "$0: $base_config is no longer the loopback-only config" \
    "(interface lo, no multicast, peer 127.0.0.1)" >&2
  exit 1
fi

umask 077 # private keys (and everything else here) readable by the owner only
mkdir -p "$1"
out=$(cd "$1" && pwd)
check_path "$out"
cd "$out"
rm -rf stliod replay client
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Runs a command with its chatter (stderr) shown only when it fails.
quiet() {
  "$@" 2> "$tmp/stderr" || {
    cat "$tmp/stderr" >&2
    echo "$0: failed: $*" >&2
    return 1
  }
}

# X.509 v3 extensions: the CAs may sign certificates, the participants' may not (their key signs
# the authentication handshake). The CAs also sign with digitalSignature: the permissions CA
# signs the governance and permissions documents itself (S/MIME, checked for that purpose). Our
# own config file, so that the system's openssl.cnf does not add to or change them.
cat > "$tmp/openssl.cnf" << 'EOF'
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
[ ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, digitalSignature, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[ participant_ext ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF

# An EC key on prime256v1 (P-256): with RSA-2048 the only kinds Cyclone's authentication
# plugin accepts.
new_key() {
  quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
    -pkeyopt ec_param_enc:named_curve -out "$1"
}

# A self-signed CA valid 10 years. A random tag in its name tells two runs' CAs apart in logs
# (the participants' names are the same in every run; only the CA key makes them trusted).
new_ca() { # NAME (file stem), TITLE
  new_key "$1_key.pem"
  quiet openssl req -config "$tmp/openssl.cnf" -x509 -new -sha256 -days 3650 -key "$1_key.pem" \
    -subj "/O=stlio-test/CN=stlio-test $2 $(openssl rand -hex 4)" -extensions ca_ext \
    -out "$1.pem"
}

# 1. The identity CA signs the participants' identity certificates (authentication); the
#    permissions CA signs the governance and permissions documents (access control). Separate
#    CAs as the specification allows: either can be replaced without the other.
new_ca identity_ca "identity CA"
new_ca permissions_ca "permissions CA"

# 2. Governance: one document for the whole system. No unauthenticated participant, joining
#    needs valid permissions, and everything on the wire is encrypted: discovery (SEDP),
#    liveliness, whole RTPS messages, and for every topic its metadata (submessages) and data.
#    Access control (read / write) is enforced per topic by the permissions below. Domains 0-230:
#    Cyclone's access control plugin refuses a document naming a domain id above 230 (stliod
#    takes 0-232; domains 231 and 232 cannot be secured with it).
cat > governance.xml << 'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

# Signs DOCUMENT.xml into DOCUMENT.p7s with the permissions CA: S/MIME, the XML in clear text
# (-text) with a detached signature, as the access control plugin reads it; checked at once.
sign() {
  quiet openssl smime -sign -text -in "$1.xml" -out "$1.p7s" \
    -signer permissions_ca.pem -inkey permissions_ca_key.pem
  quiet openssl smime -verify -text -in "$1.p7s" -CAfile permissions_ca.pem -out /dev/null
}
sign governance

# A <publish> or <subscribe> criterion for a space-separated list of topic names.
criterion_xml() { # publish|subscribe TOPICS
  local t
  printf '        <%s>\n          <topics>\n' "$1"
  for t in $2; do printf '            <topic>%s</topic>\n' "$t"; done
  printf '          </topics>\n        </%s>\n' "$1"
}

# The permissions' validity: from now (UTC) for 10 years, as the certificates.
not_before=$(date -u +%Y-%m-%dT%H:%M:%SZ)
not_after=$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%SZ)

# 3. A participant NAME: key, identity certificate signed by the identity CA, permissions for
#    exactly the topics it publishes / subscribes (on the domain ids 0-230, as the governance;
#    anything else is denied), signed by the permissions CA, and its secure loopback Cyclone
#    config.
participant() { # NAME PUBLISH SUBSCRIBE
  local name=$1 publish=$2 subscribe=$3
  mkdir -p "$name"
  new_key "$name/key.pem"
  quiet openssl req -config "$tmp/openssl.cnf" -new -sha256 -key "$name/key.pem" \
    -subj "/O=stlio-test/CN=$name" -out "$tmp/$name.csr"
  quiet openssl x509 -req -sha256 -days 3650 -in "$tmp/$name.csr" -CA identity_ca.pem \
    -CAkey identity_ca_key.pem -set_serial "0x$(openssl rand -hex 8)" \
    -extfile "$tmp/openssl.cnf" -extensions participant_ext -out "$name/cert.pem"
  quiet openssl verify -CAfile identity_ca.pem "$name/cert.pem" > /dev/null

  # The grant's subject name is the certificate's (RFC 2253: CN=NAME,O=stlio-test); Cyclone
  # compares it attribute by attribute with the certificate's subject.
  local subject
  subject=$(openssl x509 -in "$name/cert.pem" -noout -subject -nameopt RFC2253)
  subject=${subject#subject=}
  # The rules list no <partitions>: that means the default partition (DDS Security 9.4.1.3.2.3.1.4),
  # the only one stlio and ROS 2 use.
  {
    cat << EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>230</max></id_range>
        </domains>
EOF
    [[ -z $publish ]] || criterion_xml publish "$publish"
    [[ -z $subscribe ]] || criterion_xml subscribe "$subscribe"
    cat << EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$name/permissions.xml"
  sign "$name/permissions"

  # The loopback config (interface lo, no multicast, the peer 127.0.0.1) with <Security> added
  # in its <Domain>: the three plugins, this participant's identity and permissions, the shared
  # CAs and governance. file: URIs are absolute paths.
  local security
  security=$(
    cat << EOF
    <Security>
      <Authentication>
        <Library initFunction="init_authentication" finalizeFunction="finalize_authentication"
                 path="$plugins/libdds_security_auth.so"/>
        <IdentityCA>file:$out/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:$out/$name/cert.pem</IdentityCertificate>
        <PrivateKey>file:$out/$name/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library initFunction="init_access_control" finalizeFunction="finalize_access_control"
                 path="$plugins/libdds_security_ac.so"/>
        <PermissionsCA>file:$out/permissions_ca.pem</PermissionsCA>
        <Governance>file:$out/governance.p7s</Governance>
        <Permissions>file:$out/$name/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library initFunction="init_crypto" finalizeFunction="finalize_crypto"
                 path="$plugins/libdds_security_crypto.so"/>
      </Cryptographic>
    </Security>
EOF
  )
  SECURITY="$security" awk '
    /<\/Domain>/ { print ENVIRON["SECURITY"]; inserted++ }
    { print }
    END { exit inserted == 1 ? 0 : 1 }' "$base_config" > "$name/cyclonedds.xml" || {
    echo "$0: $base_config has not exactly one </Domain>" >&2
    exit 1
  }
}

# stliod: in rt/imu and rt/points, out the rt/stlio/ topics (daemon/README.md).
outputs="rt/stlio/odometry rt/stlio/labels rt/stlio/map_delta rt/stlio/map_snapshot rt/stlio/status"
participant stliod "$outputs" "rt/imu rt/points"
# stlio-replay: out rt/imu and rt/points; in rt/stlio/labels, the acknowledgements of its flow
# control (--fast).
participant replay "rt/imu rt/points" "rt/stlio/labels"
# A client (stlio-record, a viewer): in the rt/stlio/ topics, and rt/points (stlio-record takes
# the labelled points' x y z from the input clouds); publishes nothing.
participant client "" "$outputs rt/points"

# The other users' access to the files: none (umask); the CA keys stay here, for tests only.
echo "$0: test PKI in $out (identity_ca.pem, permissions_ca.pem, governance.p7s;" \
  "stliod/ replay/ client/ each with cert.pem key.pem permissions.p7s cyclonedds.xml)" >&2
