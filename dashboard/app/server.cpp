#include "server.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <spdlog/spdlog.h>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

namespace talus::dashboard {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
namespace ssl = boost::asio::ssl;
using tcp = net::ip::tcp;
namespace fs = std::filesystem;

namespace {

constexpr const char* kFoxgloveSubprotocol = "foxglove.websocket.v1";

const char* mime_of(const std::string& path) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".png")) return "image/png";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".json")) return "application/json";
  if (ends(".map")) return "application/json";
  if (ends(".ico")) return "image/x-icon";
  return "application/octet-stream";
}

std::string url_decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
               std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

void split_target(const std::string& target, std::string& path, std::map<std::string, std::string>& query) {
  const auto q = target.find('?');
  path = url_decode(target.substr(0, q));
  if (q == std::string::npos) return;
  std::stringstream ss(target.substr(q + 1));
  std::string kv;
  while (std::getline(ss, kv, '&')) {
    if (query.size() >= 16) break;
    const auto eq = kv.find('=');
    query[url_decode(kv.substr(0, eq))] = eq == std::string::npos ? "" : url_decode(kv.substr(eq + 1));
  }
}

bool has_subprotocol(const http::request<http::string_body>& req, const char* want) {
  const auto h = req[http::field::sec_websocket_protocol];
  std::string s(h.data(), h.size());
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item == want) return true;
  }
  return false;
}

}  // namespace

struct Server::Impl : std::enable_shared_from_this<Server::Impl> {
  net::io_context& io;
  ServerOptions opts;
  Handler& handler;
  tcp::acceptor acceptor;
  std::unique_ptr<ssl::context> tls;
  std::map<std::string, std::pair<std::string, std::string>> files;  // path -> (mime, content)
  std::atomic<uint64_t> next_id{1};
  std::map<uint64_t, std::weak_ptr<Client>> clients;
  std::size_t connections = 0;
  bool stopped = false;

  // Per-client stall check hooks (the session registers a probe).
  std::map<uint64_t, std::function<bool(std::chrono::steady_clock::time_point)>> stall_probes;

  Impl(net::io_context& context, ServerOptions o, Handler& h)
      : io(context), opts(std::move(o)), handler(h), acceptor(context) {}

  void load_files() {
    if (opts.web_root.empty()) return;
    std::error_code ec;
    if (!fs::is_directory(opts.web_root, ec)) {
      throw std::runtime_error("web root " + opts.web_root +
                               " is not a folder (was the page built? cmake --build: talus_dashboard_web)");
    }
    for (auto it = fs::recursive_directory_iterator(opts.web_root, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (!it->is_regular_file() || files.size() > 256) continue;
      std::ifstream in(it->path(), std::ios::binary);
      std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const std::string rel = "/" + fs::relative(it->path(), opts.web_root).generic_string();
      files[rel] = {mime_of(rel), std::move(content)};
    }
    if (!files.count("/index.html")) throw std::runtime_error("web root " + opts.web_root + " has no index.html");
  }

  void start() {
    load_files();
    if (opts.tls) {
      tls = std::make_unique<ssl::context>(ssl::context::tls_server);
      tls->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 | ssl::context::no_sslv3 |
                       ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
      boost::system::error_code ec;
      tls->use_certificate_chain_file(opts.certificate_file, ec);
      if (ec) throw std::runtime_error("TLS certificate " + opts.certificate_file + ": " + ec.message());
      tls->use_private_key_file(opts.private_key_file, ssl::context::pem, ec);
      if (ec) throw std::runtime_error("TLS private key " + opts.private_key_file + ": " + ec.message());
    }
    boost::system::error_code ec;
    const auto addr = net::ip::make_address(opts.address, ec);
    if (ec) throw std::runtime_error("listen address '" + opts.address + "' is not an IP address: " + ec.message());
    const tcp::endpoint ep(addr, opts.port);
    acceptor.open(ep.protocol(), ec);
    if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(ep, ec);
    if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
    if (ec) {
      throw std::runtime_error("cannot listen on " + opts.address + ":" + std::to_string(opts.port) + ": " +
                               ec.message());
    }
    do_accept();
  }

  void do_accept() {
    acceptor.async_accept(net::make_strand(io),
                          [self = shared_from_this()](boost::system::error_code ec, tcp::socket s) {
                            if (self->stopped) return;
                            if (!ec) self->on_socket(std::move(s));
                            self->do_accept();
                          });
  }

  void on_socket(tcp::socket s);

  http::response<http::string_body> make_response(const http::request<http::string_body>& req, const HttpResponse& r) {
    http::response<http::string_body> res{static_cast<http::status>(r.status), req.version()};
    res.set(http::field::server, "talus-dashboard");
    res.set(http::field::content_type, r.content_type);
    res.set(http::field::cache_control, r.cache);
    res.set("X-Content-Type-Options", "nosniff");
    res.set("X-Frame-Options", "DENY");
    res.set("Referrer-Policy", "no-referrer");
    res.set("Content-Security-Policy",
            "default-src 'self'; connect-src 'self' ws: wss:; img-src 'self' data: blob:; style-src 'self' "
            "'unsafe-inline'; "
            "frame-ancestors 'none'");
    if (!r.disposition.empty()) res.set(http::field::content_disposition, r.disposition);
    res.keep_alive(req.keep_alive());
    res.body() = r.body;
    res.prepare_payload();
    return res;
  }
};

// ------------------------------------------------------------------------ WebSocket session

template <class Stream>
class WsSession : public Client, public std::enable_shared_from_this<WsSession<Stream>> {
 public:
  WsSession(std::shared_ptr<Server::Impl> srv, Stream&& stream, uint64_t id, const std::string& remote, bool foxglove)
      : srv_(std::move(srv)), ws_(std::move(stream)), queue_(srv_->opts.queue_frames, srv_->opts.queue_bytes) {
    id_ = id;
    remote_ = remote;
    foxglove_ = foxglove;
  }

  void run(http::request<http::string_body> req) {
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout t = websocket::stream_base::timeout::suggested(beast::role_type::server);
    t.handshake_timeout = std::chrono::seconds(10);
    t.idle_timeout = std::chrono::seconds(60);  // pings a silent client (at 30 s), closes a dead one
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.read_message_max(srv_->opts.max_message_bytes);
    ws_.auto_fragment(false);
    const bool fox = foxglove_;
    ws_.set_option(websocket::stream_base::decorator([fox](websocket::response_type& res) {
      res.set(http::field::server, "talus-dashboard");
      if (fox) res.set(http::field::sec_websocket_protocol, kFoxgloveSubprotocol);
    }));
    ws_.async_accept(req, [self = this->shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void send(Frame f) override {
    if (closed_) return;
    const auto r = queue_.push(std::move(f));
    if (r == FrameQueue::Push::Overflow) {
      close("send queue full (the client does not read)");
      return;
    }
    if (!writing_) do_write();
  }

  void close(const std::string& why) override {
    if (closed_) return;
    closed_ = true;
    spdlog::info("client {} ({}{}) closed: {}", id_, remote_, foxglove_ ? ", foxglove" : "", why);
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).close();
    finish();
  }

  uint64_t dropped() const override { return queue_.dropped() + skipped_; }
  bool congested() const override { return queue_.size() >= srv_->opts.queue_frames; }
  void skipped(uint64_t n) override { skipped_ += n; }
  std::size_t queued() const override { return queue_.size(); }

  bool stalled(std::chrono::steady_clock::time_point now) const {
    return writing_ && now - write_started_ > std::chrono::milliseconds(srv_->opts.write_stall_ms);
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) {
      finish();
      return;
    }
    opened_ = true;
    srv_->handler.on_open(this->shared_from_this());
    do_read();
  }

  void do_read() {
    ws_.async_read(buffer_,
                   [self = this->shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      if (!closed_) {
        closed_ = true;
        spdlog::info("client {} ({}) gone: {}", id_, remote_, ec.message());
      }
      finish();
      return;
    }
    const std::string data = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    srv_->handler.on_message(this->shared_from_this(), data, ws_.got_binary());
    if (!closed_) do_read();
  }

  void do_write() {
    if (queue_.empty() || closed_) return;
    current_ = queue_.pop();
    writing_ = true;
    write_started_ = std::chrono::steady_clock::now();
    ws_.binary(current_.binary);
    ws_.async_write(net::buffer(*current_.data), [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      self->current_ = Frame{};
      if (ec) {
        if (!self->closed_) self->close("write failed: " + ec.message());
        return;
      }
      self->do_write();
    });
  }

  void finish() {
    if (finished_) return;
    finished_ = true;
    srv_->clients.erase(id_);
    srv_->stall_probes.erase(id_);
    if (opened_) srv_->handler.on_close(this->shared_from_this());
  }

  std::shared_ptr<Server::Impl> srv_;
  websocket::stream<Stream> ws_;
  beast::flat_buffer buffer_;
  FrameQueue queue_;
  Frame current_;
  bool writing_ = false, closed_ = false, opened_ = false, finished_ = false;
  uint64_t skipped_ = 0;
  std::chrono::steady_clock::time_point write_started_;
};

// ------------------------------------------------------------------------ HTTP session

template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  HttpSession(std::shared_ptr<Server::Impl> srv, Stream&& s, std::string remote)
      : srv_(std::move(srv)), stream_(std::move(s)), remote_(std::move(remote)) {
    ++srv_->connections;
  }
  ~HttpSession() { --srv_->connections; }

  void run() { do_read(); }

 private:
  void do_read() {
    parser_.emplace();
    parser_->body_limit(16 * 1024);
    parser_->header_limit(16 * 1024);
    beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_,
                     [self = this->shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return close();
    auto req = parser_->release();
    if (websocket::is_upgrade(req)) return upgrade(std::move(req));
    HttpRequest r;
    r.method = std::string(req.method_string());
    split_target(std::string(req.target()), r.path, r.query);
    r.remote = remote_;
    auto self = this->shared_from_this();
    auto keep = std::make_shared<http::request<http::string_body>>(std::move(req));
    if (r.method != "GET" && r.method != "HEAD") {
      HttpResponse res;
      res.status = 405;
      res.content_type = "text/plain";
      res.body = "only GET\n";
      return write(srv_->make_response(*keep, res));
    }
    if (r.path.rfind("/api/", 0) != 0) {
      std::string p = r.path == "/" ? "/index.html" : r.path;
      HttpResponse res;
      auto it = srv_->files.find(p);
      if (it == srv_->files.end()) {
        res.status = 404;
        res.content_type = "text/plain";
        res.body = "not found: " + p.substr(0, 100) + "\n";
      } else {
        res.content_type = it->second.first;
        res.body = it->second.second;
        res.cache = p == "/index.html" ? "no-store" : "max-age=60";
      }
      if (r.method == "HEAD") res.body.clear();
      return write(srv_->make_response(*keep, res));
    }
    srv_->handler.http(r, [self, keep](HttpResponse res) { self->write(self->srv_->make_response(*keep, res)); });
  }

  void upgrade(http::request<http::string_body> req) {
    const bool fox = has_subprotocol(req, kFoxgloveSubprotocol);
    std::string path;
    std::map<std::string, std::string> q;
    split_target(std::string(req.target()), path, q);
    auto refuse = [&](http::status st, const std::string& why) {
      http::response<http::string_body> res{st, req.version()};
      res.set(http::field::content_type, "text/plain");
      res.body() = why + "\n";
      res.keep_alive(false);
      res.prepare_payload();
      spdlog::warn("WebSocket from {} refused: {}", remote_, why);
      write(std::move(res));
    };
    if (!fox && path != "/ws")
      return refuse(http::status::not_found,
                    "WebSocket endpoints: /ws (the page), any path with subprotocol foxglove.websocket.v1");
    if (!fox) {
      // The page's socket can e-stop: only the page this server served may open it (a foreign
      // web page in the operator's browser may not).
      const auto origin = std::string(req[http::field::origin]);
      const auto host = std::string(req[http::field::host]);
      if (!origin.empty() && origin != "http://" + host && origin != "https://" + host) {
        return refuse(http::status::forbidden, "origin " + origin.substr(0, 80) + " is not this dashboard");
      }
    }
    if (srv_->clients.size() >= srv_->opts.max_clients) {
      return refuse(http::status::service_unavailable,
                    "too many clients (" + std::to_string(srv_->opts.max_clients) + ")");
    }
    const uint64_t id = srv_->next_id++;
    auto ws = std::make_shared<WsSession<Stream>>(srv_, std::move(stream_), id, remote_, fox);
    srv_->clients[id] = ws;
    std::weak_ptr<WsSession<Stream>> weak = ws;
    srv_->stall_probes[id] = [weak](std::chrono::steady_clock::time_point now) {
      auto s = weak.lock();
      if (s && s->stalled(now)) {
        s->close("a write has not finished for too long (the client does not read)");
        return true;
      }
      return false;
    };
    ws->run(std::move(req));
  }

  void write(http::response<http::string_body> res) {
    auto sp = std::make_shared<http::response<http::string_body>>(std::move(res));
    http::async_write(stream_, *sp, [self = this->shared_from_this(), sp](beast::error_code ec, std::size_t) {
      if (ec || sp->need_eof()) return self->close();
      self->do_read();
    });
  }

  void close() {
    beast::error_code ec;
    beast::get_lowest_layer(stream_).socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  std::shared_ptr<Server::Impl> srv_;
  Stream stream_;
  std::string remote_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void Server::Impl::on_socket(tcp::socket s) {
  boost::system::error_code ec;
  const auto ep = s.remote_endpoint(ec);
  const std::string remote = ec ? "?" : ep.address().to_string() + ":" + std::to_string(ep.port());
  if (connections >= opts.max_clients * 2 + 16) {
    s.close(ec);
    return;
  }
  s.set_option(tcp::no_delay(true), ec);
  if (!tls) {
    std::make_shared<HttpSession<beast::tcp_stream>>(shared_from_this(), beast::tcp_stream(std::move(s)), remote)
        ->run();
    return;
  }
  auto stream = std::make_shared<beast::ssl_stream<beast::tcp_stream>>(beast::tcp_stream(std::move(s)), *tls);
  beast::get_lowest_layer(*stream).expires_after(std::chrono::seconds(10));
  stream->async_handshake(ssl::stream_base::server, [self = shared_from_this(), stream, remote](beast::error_code ec2) {
    if (ec2) return;
    std::make_shared<HttpSession<beast::ssl_stream<beast::tcp_stream>>>(self, std::move(*stream), remote)->run();
  });
}

// ------------------------------------------------------------------------ Server

Server::Server(net::io_context& io, ServerOptions opts, Handler& handler)
    : impl_(std::make_shared<Impl>(io, std::move(opts), handler)) {
  impl_->start();
}

Server::~Server() { stop(); }

uint16_t Server::port() const {
  boost::system::error_code ec;
  return impl_->acceptor.local_endpoint(ec).port();
}

std::string Server::url() const {
  std::string host = impl_->opts.address;
  if (host == "0.0.0.0" || host == "::") host = "127.0.0.1";
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  return std::string(impl_->opts.tls ? "https://" : "http://") + host + ":" + std::to_string(port()) + "/";
}

void Server::check_stalls() {
  const auto now = std::chrono::steady_clock::now();
  std::vector<std::function<bool(std::chrono::steady_clock::time_point)>> probes;
  for (auto& [id, p] : impl_->stall_probes) probes.push_back(p);
  for (auto& p : probes) p(now);
}

std::size_t Server::clients() const { return impl_->clients.size(); }

void Server::stop() {
  if (impl_->stopped) return;
  impl_->stopped = true;
  boost::system::error_code ec;
  impl_->acceptor.close(ec);
  std::vector<std::shared_ptr<Client>> all;
  for (auto& [id, w] : impl_->clients) {
    if (auto c = w.lock()) all.push_back(c);
  }
  for (auto& c : all) c->close("dashboard stopping");
}

}  // namespace talus::dashboard
