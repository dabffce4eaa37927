// The benchmark's report: sections of prose, tables and plots, written as one markdown file
// (bench.md), one CSV per table and one JSON file, and spliced into a document between markers.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hso_bench {

// A table cell: the text markdown shows and, for numbers, the full-precision value CSV and JSON
// keep.
struct Cell {
    std::string text;
    double number = 0;
    bool numeric = false;
};

Cell text_cell(const std::string &s);
Cell number_cell(double v, int decimals);      // NaN shows as "-"
Cell count_cell(uint64_t v);
Cell general_cell(double v);                   // shortest form: 0.5, 2, 0.0625
Cell ratio_cell(double v);                     // "1.31x"
Cell percent_cell(double fraction);            // "12.50%"
Cell bool_cell(bool v, const char *yes = "yes", const char *no = "NO");

struct Table {
    Table(std::string table_id, std::vector<std::string> column_names)
        : id(std::move(table_id)), columns(std::move(column_names)) {}
    std::string id;                      // file name of its CSV
    std::vector<std::string> columns;
    std::vector<std::vector<Cell>> rows;
    std::string caption;                 // markdown shown just before the table (may be empty)
    std::vector<std::string> notes;      // markdown paragraphs shown just after it
    void add(std::vector<Cell> row) { rows.push_back(std::move(row)); }
};

struct Plot {
    std::string file;                    // PNG beside bench.md
    std::string caption;
};

struct Section {
    std::string title;
    std::vector<std::string> paragraphs; // markdown, shown before the tables
    std::vector<Table> tables;
    std::vector<Plot> plots;
};

struct Report {
    std::string command, cpu, date, commit, settings, load;
    std::string cpu_speeds;   // cpu_speeds_text at the start and at the end of the run
    std::string simd;   // the SIMD levels the engine offers here (simd_support_text)
    std::vector<Section> sections;

    // The markdown; plot links get `plot_prefix` (the directory of the PNGs relative to the
    // markdown file that will hold it).
    std::string markdown(const std::string &plot_prefix) const;
    // bench.md, TABLE.csv per table, bench.json in dir (created if missing). Throws ToolError.
    void write(const std::string &dir) const;
};

// Replaces the lines between "<!-- hso-bench:begin -->" and "<!-- hso-bench:end -->" in the
// markdown file at path with `content`. Throws ToolError if the file or a marker is missing.
void splice_into_document(const std::string &path, const std::string &content);

}  // namespace hso_bench
