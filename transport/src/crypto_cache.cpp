// See crypto_cache.hpp: why, and what is shared.
#include "swarmform/transport/crypto_cache.hpp"

#include <dlfcn.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>

#include <array>
#include <atomic>
#include <cstring>
#include <mutex>

namespace {

using MacKeyFn = EVP_PKEY* (*)(int, ENGINE*, const unsigned char*, int);
using CipherFn = const EVP_CIPHER* (*)();
using DigestFn = const EVP_MD* (*)();
using SignInitFn = int (*)(EVP_MD_CTX*, EVP_PKEY_CTX**, const EVP_MD*, ENGINE*, EVP_PKEY*);

// libcrypto's own definitions, the next ones after this program's in the lookup order.
template <class Fn>
Fn real(const char* name) {
  void* f = dlvsym(RTLD_NEXT, name, "OPENSSL_3.0.0");
  if (!f) f = dlsym(RTLD_NEXT, name);
  return reinterpret_cast<Fn>(f);
}

std::atomic<bool> enabled{false};
EVP_CIPHER* aes128 = nullptr;
EVP_CIPHER* aes256 = nullptr;
EVP_MD* sha256 = nullptr;

// Master keys in use are few (one per remote writer and participant): a small table, replaced
// round robin, its key bytes wiped when an entry leaves.
struct MacKey {
  int type = 0, length = 0;
  std::array<unsigned char, 64> bytes{};
  EVP_PKEY* key = nullptr;
  EVP_MD_CTX* signing = nullptr;  // EVP_DigestSignInit(SHA-256, key) done once, copied after
};
constexpr std::size_t kMacKeys = 64;
std::mutex mac_mutex;
std::array<MacKey, kMacKeys> mac_keys;
std::size_t mac_next = 0;

}  // namespace

extern "C" {

EVP_PKEY* EVP_PKEY_new_mac_key(int type, ENGINE* engine, const unsigned char* key, int keylen) {
  static const MacKeyFn make = real<MacKeyFn>("EVP_PKEY_new_mac_key");
  if (!enabled.load(std::memory_order_acquire) || engine || !key || keylen <= 0 ||
      keylen > static_cast<int>(sizeof(MacKey::bytes)))
    return make(type, engine, key, keylen);
  const auto length = static_cast<std::size_t>(keylen);
  {
    const std::lock_guard lock(mac_mutex);  // nothing of libcrypto's is called under it but up_ref
    for (const MacKey& k : mac_keys)
      if (k.key && k.type == type && k.length == keylen &&
          !std::memcmp(k.bytes.data(), key, length) && EVP_PKEY_up_ref(k.key))
        return k.key;
  }
  EVP_PKEY* made = make(type, engine, key, keylen);
  if (!made || !EVP_PKEY_up_ref(made)) return made;
  EVP_PKEY* evicted = nullptr;
  {
    const std::lock_guard lock(mac_mutex);
    MacKey& slot = mac_keys[mac_next];
    mac_next = (mac_next + 1) % kMacKeys;
    evicted = slot.key;
    EVP_MD_CTX_free(slot.signing);
    slot.signing = nullptr;
    OPENSSL_cleanse(slot.bytes.data(), slot.bytes.size());
    slot.type = type;
    slot.length = keylen;
    std::memcpy(slot.bytes.data(), key, length);
    slot.key = made;
  }
  EVP_PKEY_free(evicted);  // the table's reference; a caller may still hold its own
  return made;
}

// For a cached MAC key and SHA-256, a copy of a context initialised once: the same state as a
// fresh initialisation, without the lookup of the HMAC signature each time.
int EVP_DigestSignInit(EVP_MD_CTX* ctx, EVP_PKEY_CTX** pctx, const EVP_MD* type, ENGINE* engine,
                       EVP_PKEY* pkey) {
  static const SignInitFn init = real<SignInitFn>("EVP_DigestSignInit");
  if (!enabled.load(std::memory_order_acquire) || pctx || engine || !pkey || !ctx || type != sha256)
    return init(ctx, pctx, type, engine, pkey);
  {
    const std::lock_guard lock(mac_mutex);
    for (const MacKey& k : mac_keys)
      if (k.key == pkey && k.signing) return EVP_MD_CTX_copy_ex(ctx, k.signing);
  }
  EVP_MD_CTX* made = EVP_MD_CTX_new();
  if (!made || init(made, nullptr, type, nullptr, pkey) != 1) {
    EVP_MD_CTX_free(made);
    return init(ctx, pctx, type, engine, pkey);
  }
  const int copied = EVP_MD_CTX_copy_ex(ctx, made);
  {
    const std::lock_guard lock(mac_mutex);
    for (MacKey& k : mac_keys)
      if (k.key == pkey && !k.signing) {
        k.signing = made;
        made = nullptr;
        break;
      }
  }
  EVP_MD_CTX_free(made);  // not a cached key, or another thread was first
  return copied;
}

const EVP_CIPHER* EVP_aes_128_gcm() {
  static const CipherFn legacy = real<CipherFn>("EVP_aes_128_gcm");
  return enabled.load(std::memory_order_acquire) ? aes128 : legacy();
}

const EVP_CIPHER* EVP_aes_256_gcm() {
  static const CipherFn legacy = real<CipherFn>("EVP_aes_256_gcm");
  return enabled.load(std::memory_order_acquire) ? aes256 : legacy();
}

const EVP_MD* EVP_sha256() {
  static const DigestFn legacy = real<DigestFn>("EVP_sha256");
  return enabled.load(std::memory_order_acquire) ? sha256 : legacy();
}

}  // extern "C"

namespace swarmform::transport {

void enable_crypto_caches() {
  static std::once_flag once;
  std::call_once(once, [] {
    // OpenSSL's own initialisation calls the cipher functions above: it must be over (they
    // forward until `enabled`) before anything is fetched.
    OPENSSL_init_crypto(OPENSSL_INIT_ADD_ALL_CIPHERS | OPENSSL_INIT_ADD_ALL_DIGESTS, nullptr);
    aes128 = EVP_CIPHER_fetch(nullptr, "AES-128-GCM", nullptr);
    aes256 = EVP_CIPHER_fetch(nullptr, "AES-256-GCM", nullptr);
    sha256 = EVP_MD_fetch(nullptr, "SHA256", nullptr);
    if (aes128 && aes256 && sha256) enabled.store(true, std::memory_order_release);
  });
}

bool crypto_caches_enabled() { return enabled.load(std::memory_order_acquire); }

bool crypto_caches_interpose() {
  return dlsym(RTLD_DEFAULT, "EVP_PKEY_new_mac_key") ==
         reinterpret_cast<void*>(&::EVP_PKEY_new_mac_key);
}

}  // namespace swarmform::transport
