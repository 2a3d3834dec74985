#pragma once
#include <stdexcept>
#include <string>

namespace pls4d {

// What kind of bad input or failure an Error reports; lets callers react without parsing text.
enum class ErrorCode {
  kIo,               // a file or folder cannot be opened, read or written
  kFormat,           // content is malformed (size, numbers, syntax)
  kMismatch,         // two inputs disagree (label count vs point count, missing frame)
  kConfig,           // configuration invalid (missing section, unknown id, duplicate key)
  kInvalidArgument,  // an API was called with values outside its contract
  kTransport,        // DDS returned an error
  kModel,            // checkpoint or network problem
};

const char* toString(ErrorCode code);

// The one error type for all bad input. `where` names the file, topic or field;
// what() reads "<where>: <message>".
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, std::string where, const std::string& message);

  ErrorCode code() const { return code_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  ErrorCode code_;
  std::string where_;
  std::string message_;
};

}  // namespace pls4d
