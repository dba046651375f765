// The message of the exception a call throws, for the tests that check error messages.
#pragma once

#include <exception>
#include <functional>
#include <string>

namespace geotraj::test {

// What `fn` throws (std::exception::what), or "" when it returns.
inline std::string error_of(const std::function<void()> &fn) {
    try {
        fn();
    } catch (const std::exception &e) {
        return e.what();
    }
    return "";
}

} // namespace geotraj::test
