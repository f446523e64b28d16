#pragma once
// The compare job's tables (in the shape of the thesis's tables 2.1-2.6: rows are metrics,
// columns are runs), results.csv and report.html.
#include <string>
#include <vector>

#include "game/report/run_record.h"
#include "game/report/thesis_tables.h"

namespace game {

struct Table {
  std::string title;
  std::string note;                             // one line under the title
  std::vector<std::string> columns;             // run labels
  std::vector<bool> failed;                     // per column: the run failed
  std::vector<std::string> row_labels;
  std::vector<std::vector<std::string>> cells;  // [row][column]
};

// A plot written for the report: plots/<stem>.png and .svg.
struct PlotRef {
  std::string manoeuvre;
  std::string stem;     // relative to the output folder, without extension
  std::string caption;
};

// A side-by-side video written for the report (compare --video): videos/<manoeuvre>.mp4 and its
// poster videos/<manoeuvre>.png, or why it was not made.
struct VideoRef {
  std::string manoeuvre;
  std::string stem;     // relative to the output folder, without extension; "" when not made
  std::string caption;  // which runs, which seconds
  std::string error;    // why there is no video ("" when there is)
  bool failed = false;  // a video was due and could not be written (not: no pair of runs to film)
};

// The table of one manoeuvre's runs (in matrix order). A failed run's column says why.
Table manoeuvreTable(const std::string& manoeuvre, const std::vector<const RunRecord*>& runs);
Table thesisTable(const ThesisTable& t);

std::string textTable(const Table& t);
// Two text tables beside each other when they fit in `width` characters, else one under the other.
std::string besideText(const std::string& left, const std::string& right, size_t width = 200);
std::string htmlTable(const Table& t);

// Cell text of a number: fixed decimals, "-0.00" folded to "0.00".
std::string formatNumber(double v, int decimals);
// "stopping_distance_m" -> "stopping distance [m]".
std::string humanLabel(const std::string& key);

std::string resultsCsv(const std::vector<RunRecord>& records);
// `videos` empty (no --video): the page has no video element and no word about videos.
std::string reportHtml(const std::vector<RunRecord>& records, const std::vector<PlotRef>& plots,
                       const CompareSummary& summary, const std::string& timing_note,
                       const std::vector<VideoRef>& videos = {});

}  // namespace game
