// The table readers of the case file that more than one part of it uses: the reductor's keys (in
// [reductor] and in each [[explore.reductor]]) and the [explore] table. Private to casefile/.
#pragma once

#include <optional>

#include "casefile/case_file.hpp"
#include "toml/reader.hpp"

namespace hstcad::casefile_detail {

/// The five keys of a reductor (Fig. 2.6, eq. 2.3–2.6) in `r`; nullopt (and problems) if one is
/// missing or bad. Does not call r.finish().
std::optional<reductor> read_reductor_keys(toml_reading::reader& r);

/// Reads [explore] into c.explore, if the file has one (src/casefile/explore.cpp).
void read_explore(toml_reading::reader& top, case_file& c, problem_list& p);

}  // namespace hstcad::casefile_detail
