#include "heed/hardware/svs_params.h"

#include <charconv>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "heed/common/checked_number.h"

namespace heed::hw {

namespace {

// The white space both Trim() and Tokens() (operator>>, std::isspace in the C locale) split on:
// a line Trim() keeps always has a first token.
constexpr const char* kSpace = " \t\n\v\f\r";

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(kSpace);
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(kSpace);
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Tokens(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string t;
  while (is >> t) out.push_back(t);
  return out;
}

// Finite numbers and whole integers only (heed/common/checked_number.h).
bool ToDouble(const std::string& s, double* value) {
  const std::optional<double> v = ParseFiniteIn(s);
  if (v) *value = *v;
  return v.has_value();
}

bool ToInt(const std::string& s, int* value) {
  const std::optional<int> v = ParseIntegerIn<int>(s);
  if (v) *value = *v;
  return v.has_value();
}

class Parser {
 public:
  Parser(const std::string& source, SvsParams* out) : source_(source), out_(out) { Bind(); }

  void Run(const std::string& text) {
    std::istringstream is(text);
    std::string raw;
    bool header_seen = false;
    while (std::getline(is, raw)) {
      ++line_;
      const std::string line = Trim(raw);
      if (line.empty()) continue;
      if (pending_matrix_ != nullptr) {  // continuation lines of proj / rect
        ContinueMatrix(line);
        continue;
      }
      if (!header_seen) {
        ParseHeader(line);
        header_seen = true;
        continue;
      }
      if (line[0] == '#') continue;
      if (line[0] == '[') {
        OpenSection(line);
        continue;
      }
      ParseKeyLine(line);
    }
    if (!header_seen)
      throw std::invalid_argument(source_ + ": empty; expected the header '# SVS Engine v ...'");
    if (pending_matrix_ != nullptr)
      Fail(pending_key_, "expected " + std::to_string(pending_needed_) + " numbers, found " +
                             std::to_string(pending_values_.size()) +
                             " before the end of the text");
    CheckRequired();
  }

 private:
  struct Slot {
    std::function<bool(const std::string&)> set;  // returns false when the value is malformed
    const char* expected;
  };

  void Bind() {
    auto integer = [](int* p) {
      return Slot{[p](const std::string& v) { return ToInt(v, p); }, "an integer"};
    };
    auto number = [](double* p) {
      return Slot{[p](const std::string& v) { return ToDouble(v, p); }, "a number"};
    };
    SvsStereo& st = out_->stereo;
    slots_["stereo"] = {
        {"ndisp", integer(&st.ndisp)},         {"dpp", integer(&st.dpp)},
        {"offx", integer(&st.offx)},           {"corrxsize", integer(&st.corrxsize)},
        {"corrysize", integer(&st.corrysize)}, {"thresh", integer(&st.thresh)},
        {"unique", integer(&st.unique)},       {"lr", integer(&st.lr)}};
    SvsExternal& ex = out_->external;
    slots_["external"] = {{"Tx", number(&ex.tx_mm)},  {"Ty", number(&ex.ty_mm)},
                          {"Tz", number(&ex.tz_mm)},  {"Rx", number(&ex.rx_rad)},
                          {"Ry", number(&ex.ry_rad)}, {"Rz", number(&ex.rz_rad)}};
    using CamEntry = std::pair<const char*, SvsCamera*>;
    const CamEntry cams[] = {{"left camera", &out_->left}, {"right camera", &out_->right}};
    for (const auto& [name, cam] : cams) {
      slots_[name] = {{"pwidth", integer(&cam->pwidth_px)},
                      {"pheight", integer(&cam->pheight_px)},
                      {"dpx", number(&cam->dpx_mm)},
                      {"dpy", number(&cam->dpy_mm)},
                      {"sx", number(&cam->sx)},
                      {"Cx", number(&cam->cx_px)},
                      {"Cy", number(&cam->cy_px)},
                      {"f", number(&cam->f_px)},
                      {"fy", number(&cam->fy_px)},
                      {"alpha", number(&cam->alpha)},
                      {"kappa1", number(&cam->kappa1)},
                      {"kappa2", number(&cam->kappa2)},
                      {"kappa3", number(&cam->kappa3)},
                      {"tau1", number(&cam->tau1)},
                      {"tau2", number(&cam->tau2)}};
      matrices_[name] = {{"proj", {cam->proj.val, 12}}, {"rect", {cam->rect.val, 9}}};
    }
  }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    std::ostringstream os;
    os << source_ << ":" << line_ << ": key '" << key << "' in [" << section_ << "]: " << what;
    throw std::invalid_argument(os.str());
  }
  [[noreturn]] void FailLine(const std::string& what) const {
    std::ostringstream os;
    os << source_ << ":" << line_ << ": " << what;
    throw std::invalid_argument(os.str());
  }

  void ParseHeader(const std::string& line) {
    static const std::string kHeader = "# SVS Engine v";
    if (line.rfind(kHeader, 0) != 0)
      FailLine("expected the header '# SVS Engine v ...', got '" + line + "'");
    const std::vector<std::string> t = Tokens(line.substr(kHeader.size()));
    double version = 0;
    if (t.empty() || !ToDouble(t[0], &version))
      FailLine("header '" + line + "' has no version number after 'v'");
    if (version < 2.1) FailLine("SVS version " + t[0] + " is older than 2.1 (not supported)");
    out_->version = t[0];
  }

  void OpenSection(const std::string& line) {
    if (line.back() != ']') FailLine("section header '" + line + "' lacks the closing ']'");
    const std::string name = Trim(line.substr(1, line.size() - 2));
    static const std::set<std::string> kSections = {"image",       "stereo",       "external",
                                                    "left camera", "right camera", "global"};
    if (!kSections.count(name))
      FailLine("unknown section [" + name +
               "]; expected [image] [stereo] [external] [left camera] [right camera] [global]");
    if (!sections_seen_.insert(name).second) FailLine("section [" + name + "] appears twice");
    section_ = name;
  }

  void ParseKeyLine(const std::string& line) {
    const std::vector<std::string> t = Tokens(line);
    const std::string& key = t[0];
    if (section_.empty()) FailLine("key '" + key + "' before any [section]");
    if (!keys_seen_.insert(section_ + "/" + key).second) Fail(key, "appears twice");
    // Matrices: the numbers follow on this and the next lines.
    auto msec = matrices_.find(section_);
    if (msec != matrices_.end()) {
      auto m = msec->second.find(key);
      if (m != msec->second.end()) {
        pending_key_ = key;
        pending_matrix_ = m->second.first;
        pending_needed_ = m->second.second;
        pending_values_.clear();
        AddMatrixTokens(std::vector<std::string>(t.begin() + 1, t.end()));
        return;
      }
    }
    if (t.size() != 2)
      Fail(key, t.size() < 2 ? "has no value"
                             : "expected one value, got " + std::to_string(t.size() - 1));
    auto sec = slots_.find(section_);
    if (sec != slots_.end()) {
      auto s = sec->second.find(key);
      if (s != sec->second.end()) {
        if (!s->second.set(t[1]))
          Fail(key, std::string("expected ") + s->second.expected + ", got '" + t[1] + "'");
        set_.insert(section_ + "/" + key);
        return;
      }
    }
    out_->other[section_ + "/" + key] = t[1];
  }

  void ContinueMatrix(const std::string& line) { AddMatrixTokens(Tokens(line)); }

  void AddMatrixTokens(const std::vector<std::string>& tokens) {
    for (const std::string& tok : tokens) {
      double v = 0;
      if (!ToDouble(tok, &v))
        Fail(pending_key_, "expected " + std::to_string(pending_needed_) + " numbers, got '" + tok +
                               "' after " + std::to_string(pending_values_.size()));
      if (static_cast<int>(pending_values_.size()) == pending_needed_)
        Fail(pending_key_, "more than " + std::to_string(pending_needed_) + " numbers");
      pending_values_.push_back(v);
    }
    if (static_cast<int>(pending_values_.size()) == pending_needed_) {
      std::copy(pending_values_.begin(), pending_values_.end(), pending_matrix_);
      set_.insert(section_ + "/" + pending_key_);
      pending_matrix_ = nullptr;
    }
  }

  void CheckRequired() const {
    for (const char* cam : {"left camera", "right camera"}) {
      for (const char* key : {"pwidth", "pheight", "Cx", "Cy", "f", "proj", "rect"}) {
        if (!set_.count(std::string(cam) + "/" + key)) {
          throw std::invalid_argument(source_ + ": [" + cam + "] is missing key '" + key + "'");
        }
      }
    }
    for (const SvsCamera* c : {&out_->left, &out_->right}) {
      const char* name = c == &out_->left ? "left camera" : "right camera";
      if (c->pwidth_px <= 0 || c->pheight_px <= 0)
        throw std::invalid_argument(source_ + ": [" + name +
                                    "] pwidth x pheight = " + std::to_string(c->pwidth_px) + "x" +
                                    std::to_string(c->pheight_px) + " is not a positive size");
      if (!(c->f_px > 0))
        throw std::invalid_argument(source_ + ": [" + name + "] f = " + std::to_string(c->f_px) +
                                    " is not a positive focal length in pixels");
    }
  }

  std::string source_;
  SvsParams* out_;
  int line_ = 0;
  std::string section_;
  std::set<std::string> sections_seen_, keys_seen_, set_;
  std::map<std::string, std::map<std::string, Slot>> slots_;
  std::map<std::string, std::map<std::string, std::pair<double*, int>>> matrices_;
  std::string pending_key_;
  double* pending_matrix_ = nullptr;
  int pending_needed_ = 0;
  std::vector<double> pending_values_;
};

}  // namespace

SvsParams ParseSvsParams(const std::string& text, const std::string& source) {
  SvsParams params;
  Parser parser(source, &params);
  parser.Run(text);
  // fy defaults to f when a file leaves it out (older SVS versions).
  for (SvsCamera* c : {&params.left, &params.right})
    if (!(c->fy_px > 0)) c->fy_px = c->f_px;
  return params;
}

SvsParams LoadSvsParamsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read SVS parameter file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseSvsParams(ss.str(), path);
}

std::string SvsTextFromQuadlets(const std::vector<uint32_t>& quadlets) {
  std::string text;
  for (uint32_t q : quadlets) {
    if (q == 0 || q == 0xFFFFFFFFu) break;
    for (int shift = 24; shift >= 0; shift -= 8) {  // most significant byte first
      const char c = static_cast<char>((q >> shift) & 0xFF);
      if (c == '\0') return text;
      text.push_back(c);
    }
  }
  return text;
}

}  // namespace heed::hw

// ---- Writer (the inverse of ParseSvsParams) ----

namespace heed::hw {

namespace {

// 17 significant digits: from_chars reads back the same double.
std::string SvsNumber(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  return std::string(buf, r.ptr);
}

// The `other` entries of one section, as "key value" lines.
void WriteOtherKeys(const SvsParams& params, const std::string& section, std::ostringstream* os) {
  const std::string prefix = section + "/";
  for (const auto& [key, value] : params.other)
    if (key.rfind(prefix, 0) == 0) *os << key.substr(prefix.size()) << " " << value << "\n";
}

void WriteSvsCamera(const SvsParams& params, const SvsCamera& c, const std::string& section,
                    std::ostringstream* os) {
  std::ostringstream& o = *os;
  o << "\n[" << section << "]\n";
  o << "pwidth " << c.pwidth_px << "\npheight " << c.pheight_px << "\n";
  o << "dpx " << SvsNumber(c.dpx_mm) << "\ndpy " << SvsNumber(c.dpy_mm) << "\n";
  o << "sx " << SvsNumber(c.sx) << "\n";
  o << "Cx " << SvsNumber(c.cx_px) << "\nCy " << SvsNumber(c.cy_px) << "\n";
  o << "f " << SvsNumber(c.f_px) << "\nfy " << SvsNumber(c.fy_px) << "\n";
  o << "alpha " << SvsNumber(c.alpha) << "\n";
  o << "kappa1 " << SvsNumber(c.kappa1) << "\nkappa2 " << SvsNumber(c.kappa2) << "\nkappa3 "
    << SvsNumber(c.kappa3) << "\n";
  o << "tau1 " << SvsNumber(c.tau1) << "\ntau2 " << SvsNumber(c.tau2) << "\n";
  o << "proj\n";
  for (int r = 0; r < 3; ++r)
    o << "  " << SvsNumber(c.proj(r, 0)) << " " << SvsNumber(c.proj(r, 1)) << " "
      << SvsNumber(c.proj(r, 2)) << " " << SvsNumber(c.proj(r, 3)) << "\n";
  o << "rect\n";
  for (int r = 0; r < 3; ++r)
    o << "  " << SvsNumber(c.rect(r, 0)) << " " << SvsNumber(c.rect(r, 1)) << " "
      << SvsNumber(c.rect(r, 2)) << "\n";
  WriteOtherKeys(params, section, os);
}

}  // namespace

std::string SvsParamsText(const SvsParams& params) {
  std::ostringstream o;
  o << "# SVS Engine v " << (params.version.empty() ? "4.4" : params.version)
    << " Stereo Camera Parameter File\n";
  o << "\n[image]\n";
  WriteOtherKeys(params, "image", &o);
  const SvsStereo& s = params.stereo;
  o << "\n[stereo]\n";
  o << "ndisp " << s.ndisp << "\ndpp " << s.dpp << "\noffx " << s.offx << "\ncorrxsize "
    << s.corrxsize << "\ncorrysize " << s.corrysize << "\nthresh " << s.thresh << "\nunique "
    << s.unique << "\nlr " << s.lr << "\n";
  WriteOtherKeys(params, "stereo", &o);
  const SvsExternal& e = params.external;
  o << "\n[external]\n";
  o << "Tx " << SvsNumber(e.tx_mm) << "\nTy " << SvsNumber(e.ty_mm) << "\nTz " << SvsNumber(e.tz_mm)
    << "\nRx " << SvsNumber(e.rx_rad) << "\nRy " << SvsNumber(e.ry_rad) << "\nRz "
    << SvsNumber(e.rz_rad) << "\n";
  WriteOtherKeys(params, "external", &o);
  WriteSvsCamera(params, params.left, "left camera", &o);
  WriteSvsCamera(params, params.right, "right camera", &o);
  o << "\n[global]\n";
  WriteOtherKeys(params, "global", &o);
  return o.str();
}

void SaveSvsParamsFile(const SvsParams& params, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::invalid_argument("cannot write SVS parameter file '" + path + "'");
  out << SvsParamsText(params);
  out.flush();
  if (!out) throw std::invalid_argument("cannot write SVS parameter file '" + path + "'");
}

}  // namespace heed::hw
