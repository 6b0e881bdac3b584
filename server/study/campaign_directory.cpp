#include "server/study/campaign_directory.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "hstsim_version.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/text_file.hpp"
#include "server/study/campaign_summary.hpp"
#include "server/study/campaign_table.hpp"
#include "server/study/results_file.hpp"
#include "server/study/results_mat.hpp"
#include "server/study/results_table.hpp"

namespace hstsim::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kCampaignFile = "campaign.json";
constexpr const char* kResultsFile = "results.csv";
constexpr const char* kResumeFile = "results.resume.csv";

std::string in_dir(const std::string& dir, const char* file) { return (fs::path(dir) / file).string(); }

json record_json(const Campaign& c, const Shard& shard) {
  CampaignSpec spec = c.spec();
  spec.hstsim_version = kVersion;
  json j = campaign_spec_to_json(spec, c.total());
  if (shard.count > 1) j["shard"] = {{"index", shard.index}, {"count", shard.count}};
  return j;
}

void write_record(const Campaign& c, const Shard& shard, const std::string& dir) {
  codec::write_text_file(in_dir(dir, kCampaignFile), record_json(c, shard).dump(2) + "\n");
}

/// `dir` is usable for a new campaign: absent, or without a campaign in it.
void claim_directory(const std::string& dir, const char* flag) {
  if (fs::exists(in_dir(dir, kCampaignFile)) || fs::exists(in_dir(dir, kResultsFile)))
    throw Refusal(flag, dir + " holds a campaign already: finish it with --resume " + dir + ", or choose another directory");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Refusal(flag, "cannot create " + dir + ": " + ec.message());
}

/// What results.csv of a (part-)finished shard holds.
struct TableScan {
  std::vector<bool> done;   // per position of the shard
  std::uint64_t failed = 0; // done samples with a row that is not finished
  bool clean = true;        // no cut-short row, no sample with fewer rows than it should have
};

TableScan scan_table(const std::string& path, const std::string& header, const Campaign& c, const Shard& shard,
                     std::size_t status_column) {
  TableScan scan;
  scan.done.assign(static_cast<std::size_t>(shard.size(c.total())), false);
  ResultsReader in(path);
  if (in.header() != header) throw std::runtime_error(path + ": its columns are not this campaign's");
  std::string row;
  bool have = false;
  std::uint64_t current = 0, rows = 0;
  bool failed = false;
  auto close_group = [&] {
    if (!have) return;
    if (rows == c.rows_per_sample()) {
      scan.done[static_cast<std::size_t>((current - shard.index) / shard.count)] = true;
      scan.failed += failed ? 1 : 0;
    } else {
      scan.clean = false;
    }
  };
  while (in.next(row)) {
    std::uint64_t s = 0;
    if (!row_sample(row, s)) throw std::runtime_error(path + ": a row does not start with a sample number");
    if (s >= c.total() || !shard.owns(s))
      throw std::runtime_error(path + ": sample " + std::to_string(s) + " does not belong to this shard");
    if (have && s < current) throw std::runtime_error(path + ": the rows are not in sample order at sample " + std::to_string(s));
    if (!have || s != current) {
      close_group();
      have = true;
      current = s;
      rows = 0;
      failed = false;
    }
    ++rows;
    const std::vector<std::string> f = split_csv_line(row);
    if (f.size() <= status_column) throw std::runtime_error(path + ": sample " + std::to_string(s) + " has a short row");
    failed = failed || f[status_column] != "finished";
  }
  close_group();
  if (in.truncated()) scan.clean = false;
  return scan;
}

/// Keeps only the complete samples of `path` (after a process was killed in mid-write).
void drop_incomplete(const std::string& path, const std::string& header, const TableScan& scan, const Shard& shard) {
  const std::string tmp = path + ".tmp";
  {
    ResultsReader in(path);
    ResultsWriter out(tmp, header);
    std::string row, chunk;
    while (in.next(row)) {
      std::uint64_t s = 0;
      row_sample(row, s);
      if (!scan.done[static_cast<std::size_t>((s - shard.index) / shard.count)]) continue;
      chunk = row + "\n";
      out.write(chunk);
    }
    out.close();
  }
  fs::rename(tmp, path);
}

/// Summary, worst samples and plots, from results.csv.
void finish(const Campaign& c, const std::string& dir, const CampaignPlots& plots, BatchResult& result) {
  const std::vector<ControllerRows> table = read_campaign_table(c, in_dir(dir, kResultsFile));
  const std::vector<WorstSample> worst = select_worst(c, table);
  for (const ControllerRows& r : table) result.runs_not_finished += r.count - r.finished;
  write_worst_files(c, dir, worst);
  codec::write_text_file(in_dir(dir, "summary.json"), summary_to_json(c, table, worst).dump(2) + "\n");
  if (c.wants_mat())
    write_results_mat(c, in_dir(dir, kResultsFile), in_dir(dir, "results.mat"),
                      codec::parse_mat_version(c.spec().mat_version, "mat_version"));
  if (!plots.draw) {
    result.warnings.push_back("no plots: " + plots.none_because);
  } else {
    try {
      plots.draw(c, table, dir);
    } catch (const std::exception& e) {
      result.warnings.push_back(std::string("no plots: ") + e.what());
    }
  }
  result.finished = true;
}

BatchResult run_into(const Campaign& c, const Shard& shard, const std::string& dir, const std::string& table_path,
                     const TableScan* prior, const BatchOptions& o) {
  BatchResult result;
  ResultsWriter writer(table_path, results_header(c.columns()));
  ScheduleRequest req;
  req.campaign = &c;
  req.shard = shard;
  req.done = prior ? &prior->done : nullptr;
  req.done_failed = prior ? prior->failed : 0;
  req.jobs = o.jobs;
  req.stop = o.stop;
  req.on_progress = o.on_progress;
  const ScheduleOutcome out = run_samples(req, [&](std::uint64_t, const std::string& rows) { writer.write(rows); });
  writer.close();
  result.progress = out.progress;
  result.error = out.error;
  result.complete = !out.interrupted && out.error.empty();
  (void)dir;
  return result;
}

std::size_t status_column(const Campaign& c) { return 1 + c.columns().size() + 1; }

}  // namespace

CampaignRecord read_campaign_record(const std::string& dir) {
  const std::string file = in_dir(dir, kCampaignFile);
  json j = read_json_file(file, dir, "holds no campaign (no readable " + file + ")");
  CampaignRecord rec;
  if (j.is_object() && j.contains("shard")) {
    try {
      codec::ObjectReader r(j["shard"], "shard");
      rec.shard.index = static_cast<std::uint64_t>(r.required_integer("index"));
      rec.shard.count = static_cast<std::uint64_t>(r.required_integer("count"));
      r.finish();
      if (rec.shard.count == 0 || rec.shard.index >= rec.shard.count) throw Refusal("shard", "index must be < count");
    } catch (const Refusal& e) {
      throw Refusal(file, to_string(e.error()));
    }
    j.erase("shard");
  }
  try {
    rec.spec = campaign_spec_from_json(j, dir);
  } catch (const Refusal& e) {
    throw Refusal(file, to_string(e.error()));
  }
  return rec;
}

BatchResult start_campaign(const CampaignSpec& spec, const Shard& shard, const std::string& dir, const BatchOptions& o) {
  return start_campaign(Campaign(spec, o.plugins), shard, dir, o);
}

BatchResult start_campaign(const Campaign& c, const Shard& shard, const std::string& dir, const BatchOptions& o) {
  claim_directory(dir, "--out");
  write_record(c, shard, dir);
  BatchResult result = run_into(c, shard, dir, in_dir(dir, kResultsFile), nullptr, o);
  if (result.complete && shard.count == 1) finish(c, dir, o.plots, result);
  return result;
}

BatchResult resume_campaign(const std::string& dir, const BatchOptions& o) {
  const CampaignRecord rec = read_campaign_record(dir);
  if (rec.spec.hstsim_version != kVersion)
    throw Refusal("--resume", dir + " was started by hstsim " + rec.spec.hstsim_version + ", this is " + kVersion +
                                  ": finish it with that version, or start the campaign again");
  const Campaign c(rec.spec, o.plugins);
  const std::string header = results_header(c.columns());
  const std::string table = in_dir(dir, kResultsFile), staged = in_dir(dir, kResumeFile);
  if (!fs::exists(table)) ResultsWriter(table, header).close();  // killed before its first row
  try {
    // A resume that was itself killed left its rows beside the table: keep what is complete.
    if (fs::exists(staged)) {
      const TableScan s = scan_table(staged, header, c, rec.shard, status_column(c));
      if (!s.clean) drop_incomplete(staged, header, s, rec.shard);
      const TableScan t = scan_table(table, header, c, rec.shard, status_column(c));
      if (!t.clean) drop_incomplete(table, header, t, rec.shard);
      merge_results({table, staged}, table, header);
      fs::remove(staged);
    }
    TableScan scan = scan_table(table, header, c, rec.shard, status_column(c));
    if (!scan.clean) drop_incomplete(table, header, scan, rec.shard);
    BatchResult result;
    const bool all = std::all_of(scan.done.begin(), scan.done.end(), [](bool d) { return d; });
    if (all) {
      result.complete = true;
      result.progress.total = result.progress.done = scan.done.size();
      result.progress.failed = scan.failed;
    } else {
      result = run_into(c, rec.shard, dir, staged, &scan, o);
      merge_results({table, staged}, table, header);
      fs::remove(staged);
    }
    if (result.complete && rec.shard.count == 1) finish(c, dir, o.plots, result);
    return result;
  } catch (const std::runtime_error& e) {  // a failure of the run, not a refusal: reported, rows kept
    BatchResult failed;
    failed.error = e.what();
    return failed;
  }
}

BatchResult merge_campaigns(const std::vector<std::string>& dirs, const std::string& out,
                            const CampaignPlots& plots, const codec::PluginLoader& plugins) {
  if (dirs.empty()) throw Refusal("batch-merge", "no shard directories given");
  std::vector<CampaignRecord> recs;
  for (const std::string& d : dirs) recs.push_back(read_campaign_record(d));
  const json first = campaign_spec_to_json(recs.front().spec, 0);
  const std::uint64_t count = recs.front().shard.count;
  std::vector<std::string> by_index(count);
  for (std::size_t i = 0; i < recs.size(); ++i) {
    if (campaign_spec_to_json(recs[i].spec, 0) != first)
      throw Refusal(dirs[i], "is a shard of another campaign than " + dirs.front() + " (their campaign.json differ)");
    if (recs[i].shard.count != count)
      throw Refusal(dirs[i], "is shard " + std::to_string(recs[i].shard.index) + "/" + std::to_string(recs[i].shard.count) +
                                 ", " + dirs.front() + " is one of " + std::to_string(count));
    std::string& slot = by_index[recs[i].shard.index];
    if (!slot.empty()) throw Refusal(dirs[i], "is shard " + std::to_string(recs[i].shard.index) + " again (also " + slot + ")");
    slot = dirs[i];
  }
  for (std::uint64_t k = 0; k < count; ++k)
    if (by_index[k].empty()) throw Refusal("batch-merge", "shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");

  const Campaign c(recs.front().spec, plugins);
  const std::string header = results_header(c.columns());
  std::vector<std::string> tables;
  for (const std::string& d : by_index) tables.push_back(in_dir(d, kResultsFile));
  claim_directory(out, "--out");
  BatchResult result;
  try {
    std::uint64_t expected = 0;
    const Shard whole;
    auto missing = [&](std::uint64_t s) {
      const std::string& d = by_index[static_cast<std::size_t>(s % count)];
      return Refusal(d, "sample " + std::to_string(s) + " is not in its results.csv: finish the shard with hstsim batch --resume " + d);
    };
    merge_results(tables, in_dir(out, kResultsFile), header, [&](std::uint64_t s, std::uint64_t rows) {
      if (s != expected) throw missing(expected);
      if (rows != c.rows_per_sample()) throw missing(s);
      ++expected;
    });
    if (expected != c.total()) throw missing(expected);
    write_record(c, whole, out);
    result.complete = true;
    result.progress.total = result.progress.done = c.total();
    finish(c, out, plots, result);
  } catch (const Refusal&) {
    std::error_code ec;
    fs::remove(in_dir(out, kResultsFile), ec);
    fs::remove(in_dir(out, kResultsFile) + ".tmp", ec);
    throw;
  } catch (const std::runtime_error& e) {
    result.error = e.what();
  }
  return result;
}

}  // namespace hstsim::study
