#!/usr/bin/env python3
# Print the 6 deterministic GUID-prefix bytes DDS-Security PKI-DH derives from a
# certificate's subject (SHA256 over DER subject, 0x80 | first 47 bits).
# Lower value => that participant sends the handshake request (initiator).
import sys, hashlib
from cryptography import x509
for path in sys.argv[1:]:
    cert = x509.load_pem_x509_certificate(open(path, 'rb').read())
    md = hashlib.sha256(cert.subject.public_bytes()).digest()
    hb, out = 0x80, []
    for i in range(6):
        out.append(hb | (md[i] >> 1)); hb = (md[i] << 7) & 0xff
    print(bytes(out).hex(), cert.subject.rfc4514_string(), path)
