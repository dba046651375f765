#include "storage/solution.hpp"

#include "storage/error.hpp"

namespace geotraj::storage {

std::string_view to_string(SolutionStatus status) {
    switch (status) {
    case SolutionStatus::Ok:
        return "ok";
    case SolutionStatus::Failed:
        return "failed";
    }
    throw Error("unknown solution status " + std::to_string(static_cast<int>(status)));
}

SolutionStatus parse_solution_status(std::string_view name) {
    if (name == "ok") {
        return SolutionStatus::Ok;
    }
    if (name == "failed") {
        return SolutionStatus::Failed;
    }
    throw Error("unknown solution status '" + std::string(name) + "'");
}

} // namespace geotraj::storage
