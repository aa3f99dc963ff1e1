/* libssl.so for civetweb: the OpenSSL 1.1 name civetweb looks for, over OpenSSL 3.

   Debian 12's civetweb 1.15 (libcivetweb1 1.15+dfsg-4) is built to dlopen "libssl.so"
   and "libcrypto.so" at run time and to use OpenSSL 1.1's API, so it looks up
   SSL_get_peer_certificate there. OpenSSL 3 (Debian 12's libssl3) has that only as a
   macro over SSL_get1_peer_certificate, so the lookup fails and civetweb's TLS never
   initialises (and a TLS port it was given anyway crashes on the first connection).

   This library is that missing function and nothing else. Its SONAME is "libssl.so" and
   it needs libssl.so.3 and libcrypto.so.3, so a dlsym of any other OpenSSL function
   through its handle finds OpenSSL 3's. http_endpoint.cpp dlopens it by absolute path
   (RTLD_NOW | RTLD_GLOBAL) before civetweb initialises TLS; civetweb's own
   dlopen("libssl.so") then gets this already-loaded object, which glibc matches by
   SONAME. Both OpenSSL versions agree on the semantics: the 1.1 function already
   returned a reference the caller frees, which is what the 3.0 one was renamed for. */
typedef struct ssl_st SSL;
typedef struct x509_st X509;

extern X509 *SSL_get1_peer_certificate(const SSL *s);

X509 *SSL_get_peer_certificate(const SSL *s);
X509 *SSL_get_peer_certificate(const SSL *s) { return SSL_get1_peer_certificate(s); }
