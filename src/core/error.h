#pragma once
// One error type for everything that comes from outside the program (files, settings, the
// device): it names the file (or setting, or device) and the problem, in one line.
#include <stdexcept>
#include <string>

namespace afterglow {

class Error : public std::runtime_error {
public:
    Error(std::string where, const std::string& what)
        : std::runtime_error(where.empty() ? what : where + ": " + what), where_(std::move(where)) {}
    const std::string& where() const { return where_; }

private:
    std::string where_;
};

}  // namespace afterglow
