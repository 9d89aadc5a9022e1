// Caches in front of the OpenSSL 3 calls that Fast DDS 2.9's builtin crypto plugin makes for
// every secured message, and of the ciphers Cyclone DDS 0.10's initialises a context with for
// every message (docs/dds-notes.md 9b, "Per-message key objects"). Written here
// because no library offers it: the plugin is the vendor's, and OpenSSL 3 made these calls
// slow (a provider lookup each time).
//
// This module defines EVP_PKEY_new_mac_key, EVP_DigestSignInit, EVP_sha256, EVP_aes_128_gcm
// and EVP_aes_256_gcm. Programs linking it export them (CMake: the transport's link options),
// so the dynamic linker binds every library's calls, the DDS plugins' included, to these.
// Until enable_crypto_caches() they only forward to libcrypto's own; after it:
// - EVP_PKEY_new_mac_key returns a further reference to the key object made earlier for the
//   same type and key bytes (the plugin makes one for each message it decodes, from the same
//   master key, and frees it after one HMAC);
// - EVP_DigestSignInit with such a key and SHA-256 copies a context initialised once for it;
// - EVP_sha256 and EVP_aes_*_gcm return algorithms fetched once, so initialising a context
//   no longer looks them up by name.
// The values computed are the same; only the objects are shared.
#pragma once

namespace swarmform::transport {

// Turns the caches on for the rest of the process (idempotent, thread-safe). Call it before a
// secured participant is made.
void enable_crypto_caches();

// For tests: whether the caches are on, and whether the dynamic linker binds
// EVP_PKEY_new_mac_key to this module's definition (as the DDS libraries see it).
bool crypto_caches_enabled();
bool crypto_caches_interpose();

}  // namespace swarmform::transport
