#include "lsp/json_rpc.h"

#include <charconv>
#include <istream>
#include <ostream>

namespace lr::lsp {
namespace {

// One header line without its line break; false at the end of the stream.
bool ReadHeaderLine(std::istream& in, std::string& line) {
  line.clear();
  for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
    if (c == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    // A header line is short; a stream of garbage without line breaks is cut at 64 KiB.
    if (line.size() < (std::size_t{64} << 10)) line.push_back(static_cast<char>(c));
  }
  return false;
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

}  // namespace

ReadStatus ReadMessage(std::istream& in, std::string& body, std::string& error,
                       std::size_t max_bytes) {
  body.clear();
  error.clear();
  bool have_length = false;
  bool bad_length = false;
  std::size_t length = 0;
  std::string line;
  bool any_header = false;
  while (true) {
    if (!ReadHeaderLine(in, line)) return ReadStatus::kEnd;
    if (line.empty()) {
      if (!any_header) continue;  // blank lines between messages
      break;
    }
    any_header = true;
    const auto colon = line.find(':');
    if (colon == std::string::npos) {
      bad_length = true;
      error = "a header line without `:`";
      continue;
    }
    if (!EqualsIgnoringCase(std::string_view(line).substr(0, colon), "Content-Length")) continue;
    std::string_view value = std::string_view(line).substr(colon + 1);
    while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.remove_prefix(1);
    while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.remove_suffix(1);
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), length);
    if (ec != std::errc() || end != value.data() + value.size()) {
      bad_length = true;
      error = "Content-Length `" + std::string(value) + "` is not a number";
    } else {
      have_length = true;
    }
  }
  if (!have_length || bad_length) {
    if (error.empty()) error = "a message without Content-Length";
    return ReadStatus::kMalformed;
  }
  if (length > max_bytes) {
    // Drop the body in pieces rather than holding it.
    char buffer[1 << 16];
    std::size_t left = length;
    while (left > 0 && in) {
      const std::size_t chunk = std::min(left, sizeof buffer);
      in.read(buffer, static_cast<std::streamsize>(chunk));
      left -= static_cast<std::size_t>(in.gcount());
      if (in.gcount() == 0) break;
    }
    error = "a message of " + std::to_string(length) + " bytes, more than the " +
            std::to_string(max_bytes) + " accepted";
    return left == 0 ? ReadStatus::kMalformed : ReadStatus::kEnd;
  }
  body.resize(length);
  in.read(body.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::size_t>(in.gcount()) != length) return ReadStatus::kEnd;
  return ReadStatus::kMessage;
}

void Writer::Send(const Json& message) {
  // Invalid UTF-8 from a user's file must not throw here: replace it.
  const std::string body = message.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::lock_guard<std::mutex> lock(mutex_);
  out_ << "Content-Length: " << body.size() << "\r\n\r\n" << body;
  out_.flush();
}

}  // namespace lr::lsp
