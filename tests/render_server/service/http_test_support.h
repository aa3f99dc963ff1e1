// A tiny HTTP/1.1 client over a socket, with OpenSSL for HTTPS, for the tests of the
// civetweb endpoints (render_server's GET /metrics, the browser console): one request
// per connection, the reply read until the server closes it (or, for 101 Switching
// Protocols, until the end of its headers). libcurl is not a dependency of the project.
// Also: whether a TCP port accepts connections on a given local address, and a
// WebSocket upgrade request's headers.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <openssl/ssl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cctype>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace bathyray::testing {

struct HttpCall {
  std::string host = "127.0.0.1";  // an IPv4 literal
  int port = 0;
  std::string method = "GET";
  std::string path = "/";
  std::vector<std::string> headers;  // "Name: value"
  // Non-empty: HTTPS, verifying the server's certificate (for `host`) against this CA.
  std::string tls_ca_file;
  // With tls_ca_file: a client certificate and its key.
  std::string tls_cert_file, tls_key_file;
};

struct HttpReply {
  std::string error;  // why no reply came: TLS handshake failed, closed without one, ...
  std::string head;   // status line and headers, "" when no reply came
  std::string body;

  // The status code, 0 when no reply came.
  int status() const {
    if (head.size() < 12 || head.compare(0, 5, "HTTP/") != 0) return 0;
    return std::stoi(head.substr(9, 3));
  }
  // The first header `name` (case-insensitive), "" when absent.
  std::string Header(const std::string& name) const {
    size_t pos = head.find("\r\n");
    while (pos != std::string::npos && pos + 2 < head.size()) {
      const size_t end = head.find("\r\n", pos + 2);
      const std::string line = head.substr(pos + 2, end == std::string::npos ? end : end - pos - 2);
      const size_t colon = line.find(':');
      if (colon == name.size()) {
        bool same = true;
        for (size_t i = 0; i < colon; ++i) {
          same &= std::tolower(static_cast<unsigned char>(line[i])) ==
                  std::tolower(static_cast<unsigned char>(name[i]));
        }
        if (same) return line.substr(line.find_first_not_of(' ', colon + 1));
      }
      pos = end;
    }
    return "";
  }
};

// Connects to host:port (IPv4); -1 when refused. A 10 s receive and send timeout keeps
// a silent server from hanging the test.
inline int ConnectTcp(const std::string& host, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket failed");
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) {
    ::close(fd);
    throw std::runtime_error("not an IPv4 address: " + host);
  }
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

inline bool CanConnect(const std::string& host, int port) {
  const int fd = ConnectTcp(host, port);
  if (fd >= 0) ::close(fd);
  return fd >= 0;
}

// The headers of a WebSocket upgrade (RFC 6455 §4.1) to add to an HttpCall of GET /ws.
inline std::vector<std::string> WebSocketUpgradeHeaders() {
  return {"Upgrade: websocket", "Connection: Upgrade",
          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==", "Sec-WebSocket-Version: 13"};
}

// One request. Throws std::runtime_error when the TCP connection is refused; a TLS or
// protocol failure after connecting comes back as HttpReply::error.
inline HttpReply Http(const HttpCall& call) {
  const int fd = ConnectTcp(call.host, call.port);
  if (fd < 0) {
    throw std::runtime_error("connect to " + call.host + ":" + std::to_string(call.port) +
                             " refused");
  }
  struct Connection {
    int fd = -1;
    SSL_CTX* ctx = nullptr;
    SSL* ssl = nullptr;
    ~Connection() {
      if (ssl != nullptr) SSL_free(ssl);
      if (ctx != nullptr) SSL_CTX_free(ctx);
      ::close(fd);
    }
  } connection{fd};
  HttpReply reply;
  const auto openssl_error = [] {
    char text[256] = "";
    ERR_error_string_n(ERR_get_error(), text, sizeof text);
    ERR_clear_error();
    return std::string(text);
  };
  if (!call.tls_ca_file.empty()) {
    connection.ctx = SSL_CTX_new(TLS_client_method());
    SSL_CTX_set_verify(connection.ctx, SSL_VERIFY_PEER, nullptr);
    if (SSL_CTX_load_verify_locations(connection.ctx, call.tls_ca_file.c_str(), nullptr) != 1) {
      throw std::runtime_error("cannot load CA " + call.tls_ca_file);
    }
    if (!call.tls_cert_file.empty() &&
        (SSL_CTX_use_certificate_chain_file(connection.ctx, call.tls_cert_file.c_str()) != 1 ||
         SSL_CTX_use_PrivateKey_file(connection.ctx, call.tls_key_file.c_str(), SSL_FILETYPE_PEM) !=
             1)) {
      throw std::runtime_error("cannot load client certificate " + call.tls_cert_file);
    }
    connection.ssl = SSL_new(connection.ctx);
    SSL_set_fd(connection.ssl, fd);
    X509_VERIFY_PARAM_set1_ip_asc(SSL_get0_param(connection.ssl), call.host.c_str());
    if (SSL_connect(connection.ssl) != 1) {
      reply.error = "TLS handshake failed: " + openssl_error();
      return reply;
    }
  }
  std::string request = call.method + " " + call.path + " HTTP/1.1\r\nHost: " + call.host + ":" +
                        std::to_string(call.port) + "\r\n";
  for (const std::string& header : call.headers) request += header + "\r\n";
  request += "Connection: close\r\n\r\n";
  const auto send_all = [&](const char* data, size_t size) {
    size_t sent = 0;
    while (sent < size) {
      const long n = connection.ssl != nullptr
                         ? SSL_write(connection.ssl, data + sent, static_cast<int>(size - sent))
                         : ::send(fd, data + sent, size - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<size_t>(n);
    }
    return true;
  };
  const auto receive = [&](char* buffer, size_t size) -> long {
    return connection.ssl != nullptr ? SSL_read(connection.ssl, buffer, static_cast<int>(size))
                                     : ::recv(fd, buffer, size, 0);
  };
  if (!send_all(request.data(), request.size())) {
    reply.error = "send failed";
    return reply;
  }
  std::string response;
  char buffer[4096];
  for (;;) {
    const long n = receive(buffer, sizeof buffer);
    if (n <= 0) break;
    response.append(buffer, static_cast<size_t>(n));
    const size_t end = response.find("\r\n\r\n");
    // 101: the connection now carries WebSocket frames; the reply is its headers.
    if (end != std::string::npos && response.compare(0, 12, "HTTP/1.1 101") == 0) break;
  }
  ERR_clear_error();
  const size_t end = response.find("\r\n\r\n");
  if (response.compare(0, 5, "HTTP/") != 0 || end == std::string::npos) {
    reply.error = response.empty() ? "closed without a reply" : "not an HTTP reply: " + response;
    return reply;
  }
  reply.head = response.substr(0, end);
  reply.body = response.substr(end + 4);
  return reply;
}

}  // namespace bathyray::testing
