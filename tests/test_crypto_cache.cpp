// transport/crypto_cache: the OpenSSL calls it stands in for give the same values, from objects
// made once, and the DDS libraries' calls reach it.
#include <gtest/gtest.h>
#include <openssl/evp.h>

#include <array>
#include <thread>
#include <vector>

#include "swarmform/transport/crypto_cache.hpp"

using namespace swarmform::transport;

namespace {

using Mac = std::vector<unsigned char>;
using Key = std::array<unsigned char, 32>;

Key key_of(int seed) {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<unsigned char>(seed * 31 + i * 7);
  return k;
}

// HMAC-SHA256 as Fast DDS computes a session key: a MAC key object and EVP_DigestSign.
Mac hmac_with(EVP_PKEY* key, const std::string& text) {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  Mac out(32);
  std::size_t length = out.size();
  EXPECT_EQ(EVP_DigestSignInit(ctx, nullptr, EVP_sha256(), nullptr, key), 1);
  EXPECT_EQ(EVP_DigestSignUpdate(ctx, text.data(), text.size()), 1);
  EXPECT_EQ(EVP_DigestSignFinal(ctx, out.data(), &length), 1);
  EVP_MD_CTX_free(ctx);
  return out;
}

// The same through OpenSSL 3's EVP_MAC, which the cache does not touch: the expectation.
Mac hmac_reference(const Key& key, const std::string& text) {
  EVP_MAC* mac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  EVP_MAC_CTX* ctx = EVP_MAC_CTX_new(mac);
  char digest[] = "SHA256";
  const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string("digest", digest, 0),
                               OSSL_PARAM_construct_end()};
  Mac out(32);
  std::size_t length = 0;
  EXPECT_EQ(EVP_MAC_init(ctx, key.data(), key.size(), params), 1);
  EXPECT_EQ(EVP_MAC_update(ctx, reinterpret_cast<const unsigned char*>(text.data()), text.size()),
            1);
  EXPECT_EQ(EVP_MAC_final(ctx, out.data(), &length, out.size()), 1);
  EVP_MAC_CTX_free(ctx);
  EVP_MAC_free(mac);
  return out;
}

Mac session_key(const Key& key, const std::string& text) {
  EVP_PKEY* k = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, key.data(), key.size());
  EXPECT_NE(k, nullptr);
  Mac m = hmac_with(k, text);
  EVP_PKEY_free(k);
  return m;
}

std::vector<unsigned char> gcm(const EVP_CIPHER* cipher, const Key& key) {
  const std::array<unsigned char, 12> iv{1, 2, 3};
  const std::string text = "a command of step 7";
  std::vector<unsigned char> out(text.size() + 16);
  int length = 0, tail = 0;
  EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
  EXPECT_EQ(EVP_EncryptInit(ctx, cipher, key.data(), iv.data()), 1);
  EXPECT_EQ(EVP_EncryptUpdate(ctx, out.data(), &length,
                              reinterpret_cast<const unsigned char*>(text.data()),
                              static_cast<int>(text.size())),
            1);
  EXPECT_EQ(EVP_EncryptFinal(ctx, out.data() + length, &tail), 1);
  EXPECT_EQ(EVP_CIPHER_CTX_ctrl(ctx, EVP_CTRL_GCM_GET_TAG, 16, out.data() + length + tail), 1);
  EVP_CIPHER_CTX_free(ctx);
  return out;
}

}  // namespace

// One test, in order: the process-wide switch cannot be turned off again.
TEST(CryptoCache, SameValuesFromSharedObjectsOnceEnabled) {
  ASSERT_TRUE(crypto_caches_interpose()) << "the program does not export the cache's functions";
  const Key a = key_of(1), b = key_of(2);
  const std::string text = "SessionKey salt 0001";

  // Off: every call makes a new object, as libcrypto does.
  ASSERT_FALSE(crypto_caches_enabled());
  EVP_PKEY* k1 = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, a.data(), a.size());
  EVP_PKEY* k2 = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, a.data(), a.size());
  EXPECT_NE(k1, k2);
  EVP_PKEY_free(k1);
  EVP_PKEY_free(k2);
  const Mac before = session_key(a, text);
  EXPECT_EQ(before, hmac_reference(a, text));
  const EVP_CIPHER* legacy = EVP_aes_256_gcm();
  EXPECT_EQ(EVP_CIPHER_get0_provider(legacy), nullptr);
  const auto sealed_before = gcm(legacy, a);

  enable_crypto_caches();
  enable_crypto_caches();  // idempotent
  ASSERT_TRUE(crypto_caches_enabled());
  // On: one object per key, the same values.
  k1 = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, a.data(), a.size());
  k2 = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, a.data(), a.size());
  EVP_PKEY* other = EVP_PKEY_new_mac_key(EVP_PKEY_HMAC, nullptr, b.data(), b.size());
  EXPECT_EQ(k1, k2);
  EXPECT_NE(k1, other);
  EXPECT_EQ(hmac_with(k1, text), before);
  EXPECT_EQ(hmac_with(other, text), hmac_reference(b, text));
  EXPECT_NE(hmac_with(other, text), before);
  EVP_PKEY_free(k2);
  EVP_PKEY_free(other);
  // More keys than the table holds: the first is evicted, and the caller's reference lives on.
  for (int s = 3; s < 3 + 100; ++s)
    EXPECT_EQ(session_key(key_of(s), text), hmac_reference(key_of(s), text));
  EXPECT_EQ(hmac_with(k1, text), before);
  EVP_PKEY_free(k1);
  EXPECT_EQ(session_key(a, text), before);
  // Ciphers fetched once: a provider's object, the same ciphertext and tag.
  const EVP_CIPHER* fetched = EVP_aes_256_gcm();
  EXPECT_NE(EVP_CIPHER_get0_provider(fetched), nullptr);
  EXPECT_EQ(EVP_aes_256_gcm(), fetched);
  EXPECT_EQ(gcm(fetched, a), sealed_before);
  EXPECT_NE(EVP_CIPHER_get0_provider(EVP_aes_128_gcm()), nullptr);

  // Threads sharing the objects, as Fast DDS's receive threads do.
  std::vector<std::thread> threads;
  std::vector<int> wrong(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 300; ++i) {
        const Key k = key_of(i % 80);
        wrong[static_cast<std::size_t>(t)] += session_key(k, text) != hmac_reference(k, text);
      }
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong, std::vector<int>(4, 0));
}
