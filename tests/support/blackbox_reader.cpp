#include "blackbox_reader.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace nptest {
namespace {

std::vector<int> integers(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stoi(item));
  return out;
}

std::vector<std::string> names(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

std::int64_t signExtend(std::uint32_t v, int bits) {
  const std::uint32_t sign = 1u << (bits - 1);
  v &= (1u << bits) - 1u;
  return static_cast<std::int64_t>(v ^ sign) - static_cast<std::int64_t>(sign);
}

class Bytes {
 public:
  Bytes(const std::string& s, std::size_t pos) : s_(s), pos_(pos) {}
  bool atEnd() const { return pos_ >= s_.size(); }
  std::uint8_t byte() {
    if (atEnd()) throw std::runtime_error("the log ends inside a frame");
    return static_cast<std::uint8_t>(s_[pos_++]);
  }
  std::uint32_t unsignedVb() {
    std::uint32_t v = 0;
    for (int shift = 0; shift < 35; shift += 7) {
      const auto b = byte();
      v |= static_cast<std::uint32_t>(b & 0x7F) << shift;
      if (!(b & 0x80)) return v;
    }
    throw std::runtime_error("a variable-byte integer longer than 5 bytes");
  }
  std::int64_t signedVb() {
    const auto u = unsignedVb();
    return static_cast<std::int32_t>((u >> 1) ^ (0u - (u & 1u)));
  }
  std::string text(std::size_t n) {
    if (pos_ + n > s_.size()) throw std::runtime_error("the log ends inside an event");
    auto t = s_.substr(pos_, n);
    pos_ += n;
    return t;
  }

 private:
  const std::string& s_;
  std::size_t pos_;
};

void tag2_3s32(Bytes& in, std::int64_t* v) {
  const auto lead = in.byte();
  switch (lead >> 6) {
    case 0:
      for (int i = 0; i < 3; ++i) v[i] = signExtend(lead >> (4 - 2 * i), 2);
      break;
    case 1: {
      v[0] = signExtend(lead, 4);
      const auto b = in.byte();
      v[1] = signExtend(b >> 4, 4);
      v[2] = signExtend(b, 4);
      break;
    }
    case 2:
      v[0] = signExtend(lead, 6);
      v[1] = signExtend(in.byte(), 6);
      v[2] = signExtend(in.byte(), 6);
      break;
    default:
      for (int i = 0; i < 3; ++i) {
        const int bytes = ((lead >> (2 * i)) & 3) + 1;
        std::uint32_t u = 0;
        for (int k = 0; k < bytes; ++k) u |= static_cast<std::uint32_t>(in.byte()) << (8 * k);
        v[i] = bytes == 4 ? static_cast<std::int32_t>(u) : signExtend(u, 8 * bytes);
      }
  }
}

void tag8_4s16(Bytes& in, std::int64_t* v) {
  const auto selector = in.byte();
  // read the values as a stream of nibbles, high nibble first
  std::uint8_t current = 0;
  bool have_low = false;
  const auto nibble = [&]() -> std::uint32_t {
    if (have_low) {
      have_low = false;
      return current & 0x0F;
    }
    current = in.byte();
    have_low = true;
    return current >> 4;
  };
  for (int i = 0; i < 4; ++i) {
    constexpr int kNibbles[] = {0, 1, 2, 4};
    const int nibbles = kNibbles[(selector >> (2 * i)) & 3];
    std::uint32_t u = 0;
    for (int k = 0; k < nibbles; ++k) u = (u << 4) | nibble();
    v[i] = nibbles == 0 ? 0 : signExtend(u, 4 * nibbles);
  }
}

}  // namespace

int DecodedBlackbox::column(const std::string& field) const {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i] == field) return static_cast<int>(i);
  }
  return -1;
}

DecodedBlackbox readBlackbox(const std::string& s) {
  const std::string start = "H Product:Blackbox flight data recorder by Nicholas Sherlock\n";
  if (s.rfind(start, 0) != 0) throw std::runtime_error("no blackbox log start line");
  DecodedBlackbox log;
  std::size_t pos = 0;
  while (pos < s.size() && s[pos] == 'H') {
    const auto end = s.find('\n', pos);
    if (end == std::string::npos) throw std::runtime_error("a header line without its end");
    const auto line = s.substr(pos + 2, end - pos - 2);
    const auto colon = line.find(':');
    if (colon == std::string::npos) throw std::runtime_error("a header line without ':'");
    log.header[line.substr(0, colon)] = line.substr(colon + 1);
    pos = end + 1;
  }
  log.fields = names(log.header.at("Field I name"));
  const auto n = log.fields.size();
  const auto is_signed = integers(log.header.at("Field I signed"));
  const auto ipred = integers(log.header.at("Field I predictor"));
  const auto ienc = integers(log.header.at("Field I encoding"));
  const auto ppred = integers(log.header.at("Field P predictor"));
  const auto penc = integers(log.header.at("Field P encoding"));
  if (is_signed.size() != n || ipred.size() != n || ienc.size() != n || ppred.size() != n ||
      penc.size() != n) {
    throw std::runtime_error("the field lines disagree in length");
  }
  const auto motor_out = integers(log.header.at("motorOutput"));
  const int vbatref = std::stoi(log.header.at("vbatref"));
  const int minthrottle = std::stoi(log.header.at("minthrottle"));
  const auto& p_interval = log.header.at("P interval");
  const int p_step = std::stoi(p_interval.substr(p_interval.find('/') + 1));
  const int motor0 = log.column("motor[0]");

  Bytes in(s, pos);
  std::vector<std::int64_t> prev(n), prev2(n), cur(n), raw(n);
  while (!in.atEnd()) {
    const char kind = static_cast<char>(in.byte());
    if (kind == 'E') {
      const auto event = in.byte();
      if (event != 255) throw std::runtime_error("an event other than the log's end");
      if (in.text(11) != std::string("End of log\0", 11)) throw std::runtime_error("a bad end");
      log.ended = true;
      if (!in.atEnd()) throw std::runtime_error("bytes after the end of the log");
      break;
    }
    if (kind != 'I' && kind != 'P') throw std::runtime_error(std::string("frame type ") + kind);
    if (kind == 'P' && log.frames.empty()) throw std::runtime_error("a P-frame before any I-frame");
    const bool intra = kind == 'I';
    const auto& pred = intra ? ipred : ppred;
    const auto& enc = intra ? ienc : penc;
    for (std::size_t i = 0; i < n;) {
      switch (enc[i]) {
        case 0:
          raw[i++] = in.signedVb();
          break;
        case 1:
          raw[i++] = static_cast<std::int32_t>(in.unsignedVb());
          break;
        case 3:
          raw[i++] = -signExtend(in.unsignedVb(), 14);
          break;
        case 6: {
          std::size_t g = 1;
          while (g < 8 && i + g < n && enc[i + g] == 6) ++g;
          if (g == 1) {
            raw[i++] = in.signedVb();
          } else {
            const auto header = in.byte();
            for (std::size_t k = 0; k < g; ++k) raw[i + k] = (header >> k) & 1 ? in.signedVb() : 0;
            i += g;
          }
          break;
        }
        case 7:
          tag2_3s32(in, &raw[i]);
          i += 3;
          break;
        case 8:
          tag8_4s16(in, &raw[i]);
          i += 4;
          break;
        case 9:
          raw[i++] = 0;
          break;
        default:
          throw std::runtime_error("encoding " + std::to_string(enc[i]));
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      std::int64_t base = 0;
      switch (pred[i]) {
        case 0:
          break;
        case 1:
          base = prev[i];
          break;
        case 2:
          base = 2 * prev[i] - prev2[i];
          break;
        case 3:
          base = (prev[i] + prev2[i]) / 2;
          break;
        case 4:
          base = minthrottle;
          break;
        case 5:
          base = cur[static_cast<std::size_t>(motor0)];
          break;
        case 6:
          base = prev[i] + p_step;
          break;
        case 9:
          base = vbatref;
          break;
        case 11:
          base = motor_out.at(0);
          break;
        default:
          throw std::runtime_error("predictor " + std::to_string(pred[i]));
      }
      cur[i] = base + raw[i];
    }
    if (intra) {
      prev = prev2 = cur;
    } else {
      prev2 = prev;
      prev = cur;
    }
    log.frames.push_back(cur);
    log.frame_kinds.push_back(kind);
  }
  return log;
}

int BlackboxCsv::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

BlackboxCsv readBlackboxCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  const auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto first = cell.find_first_not_of(' ');
      out.push_back(first == std::string::npos ? "" : cell.substr(first));
    }
    return out;
  };
  BlackboxCsv csv;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + " is empty");
  csv.columns = cells(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const auto& c : cells(line)) row.push_back(std::stod(c));
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

std::string firstDifferenceBeyondRounding(const BlackboxCsv& a, const BlackboxCsv& b) {
  if (a.columns != b.columns) return "the columns differ";
  if (a.rows.size() != b.rows.size()) {
    return std::to_string(a.rows.size()) + " rows against " + std::to_string(b.rows.size());
  }
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    const double unit = a.columns[c] == "vbatLatest (V)" ? 0.01 : 1.0;
    for (std::size_t r = 0; r < a.rows.size(); ++r) {
      const double x = a.rows[r].at(c), y = b.rows[r].at(c);
      if (std::abs(x - y) > 0.5 * unit + 1e-6) {
        return a.columns[c] + " row " + std::to_string(r) + ": " + std::to_string(x) + " vs " +
               std::to_string(y);
      }
    }
  }
  return "";
}

DecodedBlackbox readBlackboxFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open " + path);
  return readBlackbox(std::string(std::istreambuf_iterator<char>(f), {}));
}

}  // namespace nptest
