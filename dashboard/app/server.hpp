#pragma once
// talus-dashboard's HTTP + WebSocket server on Boost.Beast (docs/dashboard.md, "Why Beast").
// One I/O thread runs every socket asynchronously; nothing here blocks on a client. Each
// WebSocket client has a bounded FrameQueue (talus/dashboard/frame_queue.hpp): a client that
// stops reading loses plot frames, and one whose control frames no longer fit, or whose write
// has not finished within `write_stall_ms`, is closed. The server knows no DDS: the process
// (main.cpp) implements Handler.
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <boost/asio/io_context.hpp>

#include "talus/dashboard/frame_queue.hpp"

namespace talus::dashboard {

struct HttpRequest {
  std::string method, path;  // path without the query
  std::map<std::string, std::string> query;
  std::string remote;  // client address
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::string disposition;  // Content-Disposition (downloads)
  std::string cache = "no-store";
};

// One WebSocket client, as the process sees it. Only used on the I/O thread.
class Client {
 public:
  virtual ~Client() = default;
  uint64_t id() const { return id_; }
  bool foxglove() const { return foxglove_; }
  const std::string& remote() const { return remote_; }
  virtual void send(Frame f) = 0;
  virtual void close(const std::string& why) = 0;
  virtual uint64_t dropped() const = 0;
  // The queue is full: a droppable frame would only push out another one. The caller may skip
  // building it and count it with skipped() instead.
  virtual bool congested() const = 0;
  virtual void skipped(uint64_t n) = 0;
  virtual std::size_t queued() const = 0;
  // Per-client state the process keeps (Foxglove subscriptions, the page's session token).
  std::map<uint32_t, uint32_t> subscriptions;  // Foxglove: subscription id -> channel id
  std::string session_token;
  uint64_t last_drop_reported = 0;

 protected:
  uint64_t id_ = 0;
  bool foxglove_ = false;
  std::string remote_;
};
using ClientPtr = std::shared_ptr<Client>;

class Handler {
 public:
  virtual ~Handler() = default;
  // Answers an HTTP request: call `reply` once, now or later, on the I/O thread.
  virtual void http(const HttpRequest& req, std::function<void(HttpResponse)> reply) = 0;
  virtual void on_open(const ClientPtr& c) = 0;
  virtual void on_message(const ClientPtr& c, const std::string& data, bool binary) = 0;
  virtual void on_close(const ClientPtr& c) = 0;
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 8080;
  bool tls = false;
  std::string certificate_file, private_key_file;
  std::size_t max_clients = 128;
  std::size_t queue_frames = 64, queue_bytes = 4 << 20;
  std::size_t max_message_bytes = 4096;
  int64_t write_stall_ms = 5000;
  std::string web_root;  // files served at /
};

class Server {
 public:
  Server(boost::asio::io_context& io, ServerOptions opts, Handler& handler);
  ~Server();
  uint16_t port() const;
  std::string url() const;  // http(s)://address:port/
  // Closes clients whose write has been stuck longer than write_stall_ms. Call periodically.
  void check_stalls();
  std::size_t clients() const;
  void stop();

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace talus::dashboard
