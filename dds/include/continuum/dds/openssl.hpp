// OpenSSL objects owned RAII, and reading them from PEM files: shared by the
// identity checks (security.cpp) and continuum-pki.
#pragma once

#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <memory>
#include <string>

namespace continuum::dds::ssl {

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Free<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Free<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;

/// The certificate in a PEM file, or null with the reason in *error.
X509Ptr read_certificate(const std::string& path, std::string* error);
/// The (unencrypted) private key in a PEM file, or null with the reason in *error.
KeyPtr read_private_key(const std::string& path, std::string* error);
/// The bytes a memory BIO holds.
std::string bio_text(BIO* bio);

}  // namespace continuum::dds::ssl
