#!/usr/bin/env bash
# make_test_pki.sh OUT_DIR [IDENTITY ...]
#
# Makes a TEST public-key infrastructure for DDS Security (Fast DDS builtin plugins PKI-DH,
# Access-Permissions, AES-GCM-GMAC) in OUT_DIR. Not for production: the keys are unencrypted.
#
#   ca_cert.pem, ca_key.pem          one test CA (ECDSA P-256, self-signed), used both as the
#                                    identity CA and as the permissions CA
#   <identity>_cert.pem, _key.pem    one certificate per identity (default: perception reasoning
#                                    planner bringup observer), subject CN=<identity>
#   governance.xml / .smime          the domain rules: no unauthenticated participants, join access
#                                    control, discovery, liveliness, RTPS messages and user data
#                                    encrypted (AES-GCM)
#   permissions.xml / .smime         one grant per identity, by its name (any topic prefix):
#       perception  publishes support_graph, markers/scene; subscribes cloud and */points (camera topics)
#       reasoning   subscribes support_graph, task_request; publishes removal_plan, markers/plan
#       planner     subscribes support_graph, removal_plan; publishes grasp_schedule
#       bringup     all of these (cairn bringup runs every component under one identity)
#       client      publishes task_request; subscribes removal_plan, grasp_schedule
#       camera      publishes cloud and */points
#       observer    and any other name: subscribes support_graph, removal_plan, grasp_schedule, markers/*
#   <identity>.json                  the "dds.security" object of a component config for it
#
# Needs openssl (Debian base). Exit codes: 0 ok, 1 openssl failed, 2 bad arguments.
set -euo pipefail

usage() { sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'; }
if [[ $# -lt 1 || "$1" == "-h" || "$1" == "--help" ]]; then
  usage
  [[ $# -lt 1 ]] && exit 2 || exit 0
fi
command -v openssl >/dev/null || { echo "make_test_pki.sh: openssl is not installed" >&2; exit 2; }

out=$1
shift
identities=("$@")
[[ ${#identities[@]} -eq 0 ]] && identities=(perception reasoning planner bringup observer)
for id in "${identities[@]}"; do
  [[ "$id" =~ ^[A-Za-z0-9_-]+$ ]] || { echo "make_test_pki.sh: bad identity '$id'" >&2; exit 2; }
done
mkdir -p "$out"
cd "$out"
trap 'echo "make_test_pki.sh: openssl failed" >&2; exit 1' ERR

subject_base="/C=XX/O=cairn test"
ssl() { openssl "$@" 2>/dev/null; }

# The CA. It signs the governance and permissions documents itself, so it also needs
# digitalSignature (S/MIME verification checks the signer's key usage).
ssl ecparam -name prime256v1 -genkey -noout -out ca_key.pem
ssl req -x509 -new -key ca_key.pem -sha256 -days 3650 -subj "$subject_base/CN=cairn test CA" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" \
  -out ca_cert.pem

# Identities.
for id in "${identities[@]}"; do
  ssl ecparam -name prime256v1 -genkey -noout -out "${id}_key.pem"
  ssl req -new -key "${id}_key.pem" -subj "$subject_base/CN=$id" -out "${id}.csr"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=digitalSignature,keyAgreement\n' > "${id}.ext"
  ssl x509 -req -in "${id}.csr" -CA ca_cert.pem -CAkey ca_key.pem -CAcreateserial -sha256 \
    -days 3650 -extfile "${id}.ext" -out "${id}_cert.pem"
  rm -f "${id}.csr" "${id}.ext"
done

# Governance: everything protected, nobody unauthenticated.
cat > governance.xml <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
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

# Permissions: one grant per identity, narrowed to its role's topics. Topic expressions are
# fnmatch patterns ('*' also matches '/'), so "rt/*/support_graph" covers every topic prefix.
topics() {  # topics NAME... -> <topic> elements for rt/*/NAME
  local t
  for t in "$@"; do printf '<topic>rt/*/%s</topic>' "$t"; done
}
rule() {  # rule publish|subscribe TOPIC_ELEMENTS
  [[ -z "$2" ]] && return 0
  printf '        <%s><topics>%s</topics></%s>\n' "$1" "$2" "$1"
}
grants_of() {  # grants_of IDENTITY -> the <publish>/<subscribe> rules of its role
  local cloud results
  cloud=$(topics cloud points)
  results=$(topics support_graph removal_plan grasp_schedule markers/scene markers/plan)
  case "$1" in
    perception) rule publish "$(topics support_graph markers/scene)"; rule subscribe "$cloud" ;;
    reasoning)  rule publish "$(topics removal_plan markers/plan)"
                rule subscribe "$(topics support_graph task_request)" ;;
    planner)    rule publish "$(topics grasp_schedule)"
                rule subscribe "$(topics support_graph removal_plan)" ;;
    bringup)    rule publish "$results$cloud"
                rule subscribe "$results$cloud$(topics task_request)" ;;
    client)     rule publish "$(topics task_request)"
                rule subscribe "$(topics removal_plan grasp_schedule)" ;;
    camera)     rule publish "$cloud" ;;
    *)          rule subscribe "$results" ;;
  esac
}
{
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
EOF
  for id in "${identities[@]}"; do
    # The subject in RFC 2253 form (last RDN first), as Fast DDS prints the certificate's; its
    # comparison in 2.9 is attribute by attribute in order. What no rule allows is denied.
    cat <<EOF
    <grant name="${id}_grant">
      <subject_name>CN=${id},O=cairn test,C=XX</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2035-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
$(grants_of "$id")
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
  done
  cat <<'EOF'
  </permissions>
</dds>
EOF
} > permissions.xml

ssl smime -sign -in governance.xml -text -out governance.smime -signer ca_cert.pem -inkey ca_key.pem
ssl smime -sign -in permissions.xml -text -out permissions.smime -signer ca_cert.pem -inkey ca_key.pem

for id in "${identities[@]}"; do
  cat > "${id}.json" <<EOF
{"enabled": true,
 "identity_ca": "$PWD/ca_cert.pem",
 "identity_certificate": "$PWD/${id}_cert.pem",
 "private_key": "$PWD/${id}_key.pem",
 "permissions_ca": "$PWD/ca_cert.pem",
 "governance": "$PWD/governance.smime",
 "permissions": "$PWD/permissions.smime"}
EOF
done
chmod 600 ./*_key.pem
echo "test PKI in $PWD: CA, ${identities[*]}, governance.smime, permissions.smime"
