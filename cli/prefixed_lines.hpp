// An output stream for one of several threads writing to one terminal: each
// whole line goes out at once, after a prefix naming its writer, so the
// lines of campaigns that run at once interleave but never mix.
#pragma once

#include <mutex>
#include <ostream>
#include <streambuf>
#include <string>

namespace soilunit {

class PrefixedLines : public std::streambuf {
 public:
  PrefixedLines(std::ostream& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  ~PrefixedLines() override {
    if (!line_.empty()) emit("\n");
  }

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    line_.push_back(traits_type::to_char_type(c));
    if (line_.back() == '\n') emit("");
    return c;
  }

 private:
  void emit(const char* end) {
    static std::mutex terminal;
    const std::lock_guard lock(terminal);
    out_ << prefix_ << line_ << end << std::flush;
    line_.clear();
  }
  std::ostream& out_;
  std::string prefix_, line_;
};

}  // namespace soilunit
