// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include "stirdem/case/option_table.hpp"

namespace stirdem {

// A scene lists its particles and shapes; a mill case describes a mill, a stirrer and the
// charge, and stirdem builds the rest.
enum class CaseKind { scene, mill };

// Every table a case file of this kind may hold, in the order the resolved case writes them.
const std::vector<TableSpec>& case_schema(CaseKind kind);
const TableSpec& case_table(CaseKind kind, const std::string& name);

}  // namespace stirdem
