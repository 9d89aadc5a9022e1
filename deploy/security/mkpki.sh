#!/bin/sh
# Usage: mkpki.sh OUTDIR name1 name2 ...   (creates CA + one identity per name, CN-only subjects)
set -eu
out=$1; shift; mkdir -p "$out"; cd "$out"
cat > pki.cnf <<'CNF'
[req]
distinguished_name = dn
prompt             = no
[dn]
[v3_ca]
basicConstraints       = critical,CA:TRUE
keyUsage               = critical,keyCertSign,cRLSign,digitalSignature
subjectKeyIdentifier   = hash
authorityKeyIdentifier = keyid:always
[v3_id]
basicConstraints       = critical,CA:FALSE
keyUsage               = critical,digitalSignature
subjectKeyIdentifier   = hash
authorityKeyIdentifier = keyid,issuer
CNF
openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out ca.key.pem
openssl req -config pki.cnf -new -x509 -sha256 -days 3650 -key ca.key.pem \
        -subj "/CN=myproj-ca" -extensions v3_ca -out ca.cert.pem
for n in "$@"; do
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$n.key.pem"
  openssl req -config pki.cnf -new -key "$n.key.pem" -subj "/CN=$n" -out "$n.csr"
  openssl x509 -req -sha256 -days 3650 -in "$n.csr" -CA ca.cert.pem -CAkey ca.key.pem \
        -CAcreateserial -extfile pki.cnf -extensions v3_id -out "$n.cert.pem"
  chmod 600 "$n.key.pem"
done
chmod 600 ca.key.pem
