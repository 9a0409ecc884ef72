// continuum._read_mcap: the JSON-encoded messages of an MCAP recording
// (`--record`; the format is the MCAP specification's, record/'s writer):
// the data section read record by record, chunks decompressed with zstd. A
// recording whose recorder was killed ends on a record boundary without its
// summary; every message up to there is read. CDR channels are skipped: the
// JSON channels (/tf, /monitor/margins, /monitor/agent/<id>, ...) hold
// what read_log turns into arrays.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <zstd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common.hpp"

namespace continuum::py {

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::uint8_t kChannel = 0x04, kMessage = 0x05, kChunk = 0x06;

struct Cursor {
  const std::string& s;
  std::size_t at = 0, end = 0;
  bool has(std::size_t n) const { return at + n <= end; }
  template <class T>
  T get() {
    if (!has(sizeof(T))) throw std::runtime_error("truncated record");
    T v;
    std::memcpy(&v, s.data() + at, sizeof(T));  // MCAP is little-endian, as is x86-64
    at += sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = get<std::uint32_t>();
    if (!has(n)) throw std::runtime_error("truncated string");
    std::string v = s.substr(at, n);
    at += n;
    return v;
  }
};

struct Reader {
  std::map<std::uint16_t, std::pair<std::string, std::string>> channels;  // id -> topic, encoding
  std::map<std::string, std::vector<std::pair<std::uint64_t, std::string>>> messages;

  // The records in s[begin, end); chunks recursively.
  void records(const std::string& s, std::size_t begin, std::size_t end) {
    Cursor c{s, begin, end};
    while (c.has(9)) {
      const auto op = c.get<std::uint8_t>();
      const auto len = c.get<std::uint64_t>();
      if (!c.has(len)) return;  // a recording cut short: what came before stands
      const std::size_t body = c.at, next = c.at + len;
      Cursor r{s, body, next};
      if (op == kChannel) {
        const auto id = r.get<std::uint16_t>();
        r.get<std::uint16_t>();  // schema id
        std::string topic = r.str();
        std::string encoding = r.str();
        channels[id] = {std::move(topic), std::move(encoding)};
      } else if (op == kMessage) {
        const auto id = r.get<std::uint16_t>();
        r.get<std::uint32_t>();  // sequence
        const auto log_time = r.get<std::uint64_t>();
        r.get<std::uint64_t>();  // publish time
        const auto ch = channels.find(id);
        if (ch != channels.end() && ch->second.second == "json")
          messages[ch->second.first].emplace_back(log_time, s.substr(r.at, next - r.at));
      } else if (op == kChunk) {
        r.get<std::uint64_t>();  // message start time
        r.get<std::uint64_t>();  // message end time
        const auto size = r.get<std::uint64_t>();
        r.get<std::uint32_t>();  // uncompressed CRC
        const std::string compression = r.str();
        const auto n = r.get<std::uint64_t>();
        if (!r.has(n)) throw std::runtime_error("truncated chunk");
        std::string plain;
        if (compression.empty()) {
          plain = s.substr(r.at, n);
        } else if (compression == "zstd") {
          plain.resize(size);
          const std::size_t got = ZSTD_decompress(plain.data(), size, s.data() + r.at, n);
          if (ZSTD_isError(got) || got != size)
            throw std::runtime_error("a zstd chunk does not decompress");
        } else {
          throw std::runtime_error("chunk compression '" + compression + "' is not supported");
        }
        records(plain, 0, plain.size());
      }
      c.at = next;
    }
  }
};

pyb::dict read_mcap(const std::filesystem::path& path) {
  Reader rd;
  {
    pyb::gil_scoped_release nogil;
    std::ifstream in(path, std::ios::binary);
    std::ostringstream buf;
    buf << in.rdbuf();
    const std::string s = buf.str();
    if (!in || s.size() < 8 || s.compare(0, 8, kMagic, 8) != 0) {
      pyb::gil_scoped_acquire gil;
      raise_error("ContinuumError", path.string() + ": not an MCAP file");
    }
    try {
      rd.records(s, 8, s.size());
    } catch (const std::runtime_error& e) {
      pyb::gil_scoped_acquire gil;
      raise_error("ContinuumError", path.string() + ": " + e.what());
    }
  }
  pyb::dict out;
  for (const auto& [topic, list] : rd.messages) {
    pyb::list l;
    for (const auto& [t, data] : list) l.append(pyb::make_tuple(t, pyb::str(data)));
    out[pyb::str(topic)] = l;
  }
  return out;
}

}  // namespace

void bind_mcap(pyb::module_& m) {
  m.def("_read_mcap", &read_mcap, pyb::arg("path"),
        "{topic: [(log_time_ns, JSON text), ...]} of an MCAP recording's JSON channels.");
}

}  // namespace continuum::py
