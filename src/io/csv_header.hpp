#pragma once
// CSV files that a run appends to across resumes and branches (fracture_progress.csv).

#include <string>

namespace crumble {

// Makes an existing CSV file's header `header`. A file written by an older build, whose
// header is a prefix of `header` (columns are only ever appended), gets the new header
// and empty fields for the new columns, so the rows appended after it line up. A missing
// file is left alone; a header that is neither is an error naming the file.
void widen_csv_header(const std::string& path, const std::string& header);

}  // namespace crumble
