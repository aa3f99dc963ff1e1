#include "proto/security_files.h"

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <openssl/bio.h>
#include <openssl/crypto.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/sha.h>
#include <openssl/x509.h>

#include "proto/checks.h"

namespace bathyray {
namespace {

[[noreturn]] void Fail(std::string_view option, const std::string& file, const std::string& problem) {
  Throw<std::runtime_error>(option, " '", file, "': ", problem);
}

std::string ReadFile(std::string_view option, const std::string& file) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) Fail(option, file, "no such file");
  if (std::filesystem::is_directory(status)) Fail(option, file, "is a directory, not a file");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream contents;
  if (in) contents << in.rdbuf();
  if (!in || in.bad()) Fail(option, file, "cannot be read (permissions?)");
  return contents.str();
}

struct BioFree {
  void operator()(BIO* bio) const { BIO_free(bio); }
};
struct X509Free {
  void operator()(X509* x509) const { X509_free(x509); }
};
struct PkeyFree {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
using BioPtr = std::unique_ptr<BIO, BioFree>;
using X509Ptr = std::unique_ptr<X509, X509Free>;
using PkeyPtr = std::unique_ptr<EVP_PKEY, PkeyFree>;

BioPtr MemoryBio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

// Never prompts for a pass phrase on the terminal.
int NoPassphrase(char* /*buf*/, int /*size*/, int /*rwflag*/, void* /*user*/) { return -1; }

X509Ptr FirstCertificate(const std::string& pem) {
  BioPtr bio = MemoryBio(pem);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, NoPassphrase, nullptr));
  // OpenSSL's error queue is per thread and shared with gRPC's TLS: leave it empty.
  ERR_clear_error();
  return cert;
}

std::string AsnTime(const ASN1_TIME* time) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), time);
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<size_t>(size));
}

bool IsTokenChar(char c) { return c >= 0x21 && c <= 0x7E; }

std::array<unsigned char, SHA256_DIGEST_LENGTH> Sha256(std::string_view text) {
  std::array<unsigned char, SHA256_DIGEST_LENGTH> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest.data());
  return digest;
}

}  // namespace

std::string ReadPemCertificates(std::string_view option, const std::string& file) {
  const std::string pem = ReadFile(option, file);
  BioPtr bio = MemoryBio(pem);
  int count = 0;
  while (X509Ptr cert{PEM_read_bio_X509(bio.get(), nullptr, NoPassphrase, nullptr)}) ++count;
  ERR_clear_error();
  if (count == 0) Fail(option, file, "not a PEM certificate (no readable BEGIN CERTIFICATE block)");
  return pem;
}

std::string ReadPemCertificateChain(std::string_view option, const std::string& file) {
  const std::string pem = ReadPemCertificates(option, file);
  const X509Ptr leaf = FirstCertificate(pem);
  if (X509_cmp_current_time(X509_get0_notAfter(leaf.get())) < 0) {
    Fail(option, file, "certificate expired on " + AsnTime(X509_get0_notAfter(leaf.get())));
  }
  if (X509_cmp_current_time(X509_get0_notBefore(leaf.get())) > 0) {
    Fail(option, file, "certificate not valid before " + AsnTime(X509_get0_notBefore(leaf.get())));
  }
  return pem;
}

std::string ReadPemPrivateKey(std::string_view option, const std::string& file) {
  const std::string pem = ReadFile(option, file);
  // PKCS#8 ("BEGIN ENCRYPTED PRIVATE KEY") and legacy PEM ("Proc-Type: 4,ENCRYPTED").
  if (pem.find("-----BEGIN ENCRYPTED PRIVATE KEY-----") != std::string::npos ||
      pem.find("Proc-Type: 4,ENCRYPTED") != std::string::npos) {
    Fail(option, file,
         "encrypted private key; store it unencrypted with restricted permissions "
         "(openssl pkey -in KEY -out PLAIN_KEY; chmod 600 PLAIN_KEY)");
  }
  BioPtr bio = MemoryBio(pem);
  const PkeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, NoPassphrase, nullptr));
  ERR_clear_error();
  if (!key) Fail(option, file, "not a PEM private key (no readable BEGIN ... PRIVATE KEY block)");
  return pem;
}

void CheckKeyMatchesCertificate(std::string_view key_option, const std::string& key_file,
                                const std::string& key_pem, std::string_view cert_option,
                                const std::string& cert_file, const std::string& cert_pem) {
  const X509Ptr cert = FirstCertificate(cert_pem);
  BioPtr bio = MemoryBio(key_pem);
  const PkeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, NoPassphrase, nullptr));
  const bool match = cert && key && X509_check_private_key(cert.get(), key.get()) == 1;
  ERR_clear_error();
  if (!match) {
    Fail(key_option, key_file,
         "private key does not match the certificate of " + std::string(cert_option) + " '" +
             cert_file + "'");
  }
}

PemKeyCertPair ReadPemKeyCertPair(std::string_view cert_option, const std::string& cert_file,
                                  std::string_view key_option, const std::string& key_file) {
  if (cert_file.empty() != key_file.empty()) {
    const bool has_cert = !cert_file.empty();
    throw std::runtime_error(std::string(has_cert ? cert_option : key_option) + " '" +
                             (has_cert ? cert_file : key_file) + "' given without " +
                             std::string(has_cert ? key_option : cert_option) +
                             ": a certificate goes with its private key");
  }
  if (cert_file.empty()) return {};
  PemKeyCertPair pair;
  pair.cert_chain_pem = ReadPemCertificateChain(cert_option, cert_file);
  pair.private_key_pem = ReadPemPrivateKey(key_option, key_file);
  CheckKeyMatchesCertificate(key_option, key_file, pair.private_key_pem, cert_option, cert_file,
                             pair.cert_chain_pem);
  return pair;
}

std::string LoadToken(const std::string& token_file, std::string_view option) {
  if (token_file.empty()) return "";
  const std::string contents = ReadFile(option, token_file);
  const size_t begin = contents.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) Fail(option, token_file, "empty token");
  const size_t end = contents.find_last_not_of(" \t\r\n") + 1;
  std::string token = contents.substr(begin, end - begin);
  for (size_t i = 0; i < token.size(); ++i) {
    if (!IsTokenChar(token[i])) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02X", static_cast<unsigned char>(token[i]));
      Fail(option, token_file,
           "token character " + std::to_string(i) + " is " + code +
               "; a token is one word of printable ASCII (0x21..0x7E)");
    }
  }
  return token;
}

bool TokenMatches(std::string_view given, std::string_view expected) {
  const auto given_digest = Sha256(given);
  const auto expected_digest = Sha256(expected);
  return CRYPTO_memcmp(given_digest.data(), expected_digest.data(), expected_digest.size()) == 0;
}

std::optional<std::string_view> BearerToken(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() < kScheme.size()) return std::nullopt;
  for (size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != kScheme[i]) {
      return std::nullopt;
    }
  }
  return authorization.substr(kScheme.size());
}

}  // namespace bathyray
