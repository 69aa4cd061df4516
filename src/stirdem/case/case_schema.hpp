// SPDX-License-Identifier: MIT
#pragma once

#include <vector>

#include "stirdem/case/option_table.hpp"

namespace stirdem {

// Every table a case file may hold, in the order the resolved case writes them.
const std::vector<TableSpec>& case_schema();
const TableSpec& case_table(const std::string& name);

}  // namespace stirdem
