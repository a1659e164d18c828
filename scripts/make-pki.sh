#!/usr/bin/env bash
# make-pki.sh DIR - creates a DDS Security PKI for rds-server and its clients (Cyclone DDS 0.10, builtin plugins):
# the one the tests use, and the documented starting point for a plant (docs/security.md).
#
# Creates in DIR (overwriting the files of a previous run; other files in DIR are left alone):
#   ca.pem, ca_key.pem                          identity CA (signs the identity certificates)
#   permissions_ca.pem, permissions_ca_key.pem  permissions CA (signs governance and permissions documents)
#   other_ca.pem, other_ca_key.pem              an unrelated CA that only signs the "intruder" identity
#   <id>.pem, <id>_key.pem                      identity certificate + private key, subject CN=<id>,OU=test,O=RDS,
#                                               for server, client_a, client_b, norrs (signed by ca.pem) and
#                                               intruder (signed by other_ca.pem)
#   governance.xml, governance.p7s              one domain rule for domains 0..230 (Cyclone 0.10's governance and
#                                               permissions parsers reject domain ids > 230); rds_* topics encrypted
#   <id>_permissions.xml, <id>_permissions.p7s  permissions of every identity above (norrs: no rds_request/rds_reply)
#   <id>.json                                   the identity's file for rds-server --secure / rds --secure
#
# The permissions CA is a separate CA (not ca.pem): the key that issues identities cannot rewrite policy and vice
# versa, as in a real deployment, and a test can show that a document signed by the wrong CA is refused.
# rtps_protection_kind is SIGN: discovery, liveliness, metadata and data are already ENCRYPTed per submessage and
# payload, so ENCRYPT on the RTPS message would encrypt everything twice; SIGN adds a message-level MAC that also
# covers the otherwise unprotected submessages (INFO_TS, INFO_DST, ...).
#
# Keys are EC prime256v1 (supported by the builtin PKI-DH plugin, much faster than RSA-2048 to generate and to
# handshake with). Validity: now-1day .. now+10years, for certificates and permission grants alike.
# Needs only openssl (Debian package) and base tools (date, sed, mktemp). Prints one summary line on success.
set -euo pipefail

if [[ $# -ne 1 || -z "$1" ]]; then
  echo "usage: $0 DIR" >&2
  exit 2
fi
mkdir -p "$1"
DIR="$(cd "$1" && pwd)"

WORK="$(mktemp -d "$DIR/.make-pki.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
LOG="$WORK/log"

# Runs a command quietly; on failure shows its output and stops.
run() {
  if ! "$@" >>"$LOG" 2>&1; then
    echo "make-pki.sh: command failed: $*" >&2
    cat "$LOG" >&2
    exit 1
  fi
}

START_X509="$(date -u -d '-1 day' +%Y%m%d%H%M%SZ)"
END_X509="$(date -u -d '+10 years' +%Y%m%d%H%M%SZ)"
START_XML="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
END_XML="$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)"

ORG="/O=RDS/OU=test"

# Minimal `openssl ca` configuration: `openssl ca` (unlike `x509 -req` in OpenSSL 3.0) supports -startdate,
# which gives the "valid since yesterday" start date.
cat >"$WORK/ca.cnf" <<'EOF'
[ ca ]
default_ca = rds_ca
[ rds_ca ]
database        = $ENV::CADB
new_certs_dir   = $ENV::CANEW
serial          = $ENV::CANEW/serial
default_md      = sha256
policy          = policy_any
unique_subject  = no
copy_extensions = none
email_in_dn     = no
[ policy_any ]
organizationName       = optional
organizationalUnitName = optional
commonName             = supplied
[ req ]
distinguished_name = req_dn
prompt             = no
[ req_dn ]
CN = placeholder
[ v3_ca ]
basicConstraints       = critical, CA:TRUE
keyUsage               = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier   = hash
authorityKeyIdentifier = keyid:always
[ v3_leaf ]
basicConstraints       = critical, CA:FALSE
keyUsage               = critical, digitalSignature, keyAgreement
subjectKeyIdentifier   = hash
authorityKeyIdentifier = keyid, issuer
EOF

newkey() { run openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1"; chmod 600 "$1"; }

# ca_env NAME: select (and create) the `openssl ca` database of CA NAME
export CADB="$WORK/none.index" CANEW="$WORK"
ca_env() {
  export CADB="$WORK/$1.index" CANEW="$WORK/$1.new"
  [[ -e "$CADB" ]] || : >"$CADB"
  mkdir -p "$CANEW"
}

# make_ca NAME CN: self-signed CA NAME.pem / NAME_key.pem
make_ca() {
  local name="$1" cn="$2"
  newkey "$DIR/${name}_key.pem"
  run openssl req -new -config "$WORK/ca.cnf" -key "$DIR/${name}_key.pem" -subj "$ORG/CN=$cn" -out "$WORK/$name.csr"
  ca_env "$name"
  run openssl ca -batch -notext -config "$WORK/ca.cnf" -selfsign -keyfile "$DIR/${name}_key.pem" \
    -in "$WORK/$name.csr" -out "$DIR/$name.pem" -extensions v3_ca -rand_serial \
    -startdate "$START_X509" -enddate "$END_X509"
}

# make_id NAME CA: identity certificate NAME.pem / NAME_key.pem signed by CA, CN=NAME
make_id() {
  local name="$1" ca="$2"
  newkey "$DIR/${name}_key.pem"
  run openssl req -new -config "$WORK/ca.cnf" -key "$DIR/${name}_key.pem" -subj "$ORG/CN=$name" -out "$WORK/$name.csr"
  ca_env "$ca"
  run openssl ca -batch -notext -config "$WORK/ca.cnf" -cert "$DIR/$ca.pem" -keyfile "$DIR/${ca}_key.pem" \
    -in "$WORK/$name.csr" -out "$DIR/$name.pem" -extensions v3_leaf -rand_serial \
    -startdate "$START_X509" -enddate "$END_X509"
}

# sign_doc BASE: BASE.xml -> BASE.p7s (S/MIME multipart/signed, text, signer cert included), signed by the
# permissions CA. This is the form Cyclone's own tests use (src/security/core/tests/common/etc/create_p7s).
sign_doc() {
  run openssl smime -sign -text -in "$DIR/$1.xml" -out "$DIR/$1.p7s" \
    -signer "$DIR/permissions_ca.pem" -inkey "$DIR/permissions_ca_key.pem"
}

# The subject exactly as Cyclone's access-control plugin prints it (X509_NAME_print_ex, XN_FLAG_RFC2253),
# e.g. "CN=server,OU=test,O=RDS". Cyclone splits on , / | and = without trimming blanks, so no spaces.
subject_of() { openssl x509 -noout -subject -nameopt RFC2253 -in "$1" | sed 's/^subject=//'; }

make_ca ca "RDS Test Identity CA"
make_ca permissions_ca "RDS Test Permissions CA"
make_ca other_ca "RDS Unrelated CA"
for id in server client_a client_b norrs; do make_id "$id" ca; done
make_id intruder other_ca

# ---- governance ---------------------------------------------------------------------------------------------
cat >"$DIR/governance.xml" <<'EOF'
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>rds_*</topic_expression>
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
sign_doc governance

# ---- permissions --------------------------------------------------------------------------------------------
# rule publish|subscribe "TOPICS" [PARTITION]: one <publish>/<subscribe> element. Without PARTITION the rule is
# for the default partition "" only (DDS Security 9.4.1.3.2.3.1.4); "*" is every partition.
rule() {
  local kind="$1" topics="$2" partition="${3:-}" t out=""
  for t in $topics; do out+="<topic>$t</topic>"; done
  printf '<%s><topics>%s</topics>' "$kind" "$out"
  [[ -n "$partition" ]] && printf '<partitions><partition>%s</partition></partitions>' "$partition"
  printf '</%s>' "$kind"
}

# make_perm NAME RULES...: NAME_permissions.{xml,p7s} for the subject of NAME.pem, allowing RULES.
make_perm() {
  local name="$1" subject
  shift
  subject="$(subject_of "$DIR/$name.pem")"
  cat >"$DIR/${name}_permissions.xml" <<EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${name}_grant">
      <subject_name>${subject}</subject_name>
      <validity>
        <not_before>${START_XML}</not_before>
        <not_after>${END_XML}</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        $(printf '%s' "$@")
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign_doc "${name}_permissions"
}

# The server answers every client in that client's partition ("*"); it announces itself in the default one.
make_perm server "$(rule publish "rds_reply rds_state rds_job" "*")" "$(rule publish rds_announce)" \
  "$(rule subscribe rds_request "*")"
# A client reads and writes the RRS and job topics in the partition of its own name only: the partition a
# request arrives in is the identity that sent it (rds-server's owner of sessions and jobs, docs/security.md).
for id in client_a client_b; do
  make_perm "$id" "$(rule publish rds_request "$id")" "$(rule subscribe "rds_reply rds_state rds_job" "$id")" \
    "$(rule subscribe rds_announce)"
done
# A valid identity whose permissions grant neither rds_request nor rds_reply.
make_perm norrs "$(rule subscribe "rds_state rds_job" norrs)" "$(rule subscribe rds_announce)"
# The intruder gets a valid, signed permissions document for everything: if it is refused, it is refused
# because of its identity certificate (another CA), not because of access control.
ALL="rds_request rds_reply rds_state rds_announce rds_job"
make_perm intruder "$(rule publish "$ALL" "*")" "$(rule subscribe "$ALL" "*")" "$(rule publish "$ALL")" \
  "$(rule subscribe "$ALL")"

# ---- identity files (rds-server --secure FILE, rds --secure FILE; paths relative to DIR) -----------------------
identity_file() {
  local name="$1" ca="$2"
  cat >"$DIR/$name.json" <<EOF
{
  "format": "rds-security/1",
  "identity": "$name",
  "identity_ca": "$ca.pem",
  "certificate": "$name.pem",
  "private_key": "${name}_key.pem",
  "permissions_ca": "permissions_ca.pem",
  "governance": "governance.p7s",
  "permissions": "${name}_permissions.p7s"
}
EOF
}
for id in server client_a client_b norrs; do identity_file "$id" ca; done
identity_file intruder other_ca  # (it trusts its own CA: its participant is made, and never matches ours)

# ---- self-check ---------------------------------------------------------------------------------------------
for id in server client_a client_b norrs; do run openssl verify -CAfile "$DIR/ca.pem" "$DIR/$id.pem"; done
run openssl verify -CAfile "$DIR/other_ca.pem" "$DIR/intruder.pem"
for doc in governance server_permissions client_a_permissions client_b_permissions norrs_permissions intruder_permissions; do
  run openssl smime -verify -text -in "$DIR/$doc.p7s" -CAfile "$DIR/permissions_ca.pem" -out /dev/null
done

echo "make-pki.sh: PKI in $DIR (identity CA ca.pem, permissions CA permissions_ca.pem, other_ca.pem; ids: server client_a client_b norrs intruder; valid $START_XML..$END_XML UTC)"
