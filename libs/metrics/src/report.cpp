#include "pls4d/metrics/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "pls4d/core/atomic_file.hpp"

namespace pls4d::metrics {
namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json perClass(const std::vector<double>& v) {
  auto a = nlohmann::json::array();
  for (double x : v) a.push_back(num(x));
  return a;
}

std::string pct(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", 100.0 * v);
  return buf;
}

using Table = std::vector<std::vector<std::string>>;  // first row = header

struct Section {
  std::string title;
  Table table;
};

std::vector<Section> sections(const EvalSummary& s) {
  std::vector<Section> out;
  if (s.lstq) {
    const auto& l = *s.lstq;
    out.push_back({"4D panoptic (LSTQ, %)", {{"LSTQ", "S_assoc", "S_cls", "IoU^Th", "IoU^St"},
                                               {pct(l.lstq), pct(l.s_assoc), pct(l.s_cls), pct(l.iou_things), pct(l.iou_stuff)}}});
  }
  if (s.panoptic) {
    const auto& p = *s.panoptic;
    out.push_back({"Single-scan panoptic (%)",
                   {{"PQ", "PQ-dagger", "SQ", "RQ", "mIoU", "PQ^Th", "SQ^Th", "RQ^Th", "PQ^St", "SQ^St", "RQ^St"},
                    {pct(p.pq), pct(p.pq_dagger), pct(p.sq), pct(p.rq), pct(p.miou), pct(p.pq_things), pct(p.sq_things),
                     pct(p.rq_things), pct(p.pq_stuff), pct(p.sq_stuff), pct(p.rq_stuff)}}});
  }
  if (s.mots) {
    const auto& m = *s.mots;
    out.push_back({"Tracking (%)",
                   {{"MOTSA", "sMOTSA", "MOTSP", "PTQ", "sPTQ", "PTQ^Th", "PTQ^St", "sPTQ^Th", "sPTQ^St"},
                    {pct(m.motsa), pct(m.smotsa), pct(m.motsp), pct(m.ptq), pct(m.sptq), pct(m.ptq_things),
                     pct(m.ptq_stuff), pct(m.sptq_things), pct(m.sptq_stuff)}}});
  }
  Table cls{{"class"}};
  if (s.mots) for (const char* h : {"TP", "FP", "FN", "IDS", "Prec", "Rec", "MOTSA"}) cls[0].push_back(h);
  if (s.lstq) for (const char* h : {"S_assoc", "S_cls"}) cls[0].push_back(h);
  if (s.panoptic) for (const char* h : {"PQ", "SQ", "RQ", "IoU"}) cls[0].push_back(h);
  for (std::size_t c = 1; c < s.class_names.size(); ++c) {
    std::vector<std::string> row{s.class_names[c]};
    const bool thing = s.thing[c];
    if (s.mots) {
      const auto& m = *s.mots;
      for (auto v : {m.tp[c], m.fp[c], m.fn[c]}) row.push_back(std::to_string(v));
      row.push_back(thing ? std::to_string(m.ids[c]) : "-");
      row.push_back(pct(m.precision[c]));
      row.push_back(pct(m.recall[c]));
      row.push_back(thing ? pct(m.motsa_per_class[c]) : "-");
    }
    if (s.lstq) {
      row.push_back(thing ? pct(s.lstq->assoc_per_class[c]) : "-");
      row.push_back(pct(s.lstq->iou_per_class[c]));
    }
    if (s.panoptic) {
      const auto& p = *s.panoptic;
      for (double v : {p.pq_per_class[c], p.sq_per_class[c], p.rq_per_class[c], p.iou_per_class[c]}) row.push_back(pct(v));
    }
    cls.push_back(row);
  }
  if (cls[0].size() > 1) out.push_back({"Per class (%; counts are segments)", cls});
  return out;
}

}  // namespace

nlohmann::json toJson(const EvalSummary& s) {
  nlohmann::json j;
  j["frames"] = s.frames;
  j["points"] = s.points;
  j["classes"] = s.class_names;
  if (s.lstq) {
    const auto& l = *s.lstq;
    j["lstq"] = {{"lstq", num(l.lstq)},
                 {"s_assoc", num(l.s_assoc)},
                 {"s_cls", num(l.s_cls)},
                 {"iou_things", num(l.iou_things)},
                 {"iou_stuff", num(l.iou_stuff)},
                 {"assoc_per_class", perClass(l.assoc_per_class)},
                 {"iou_per_class", perClass(l.iou_per_class)},
                 {"tubes_per_class", l.tubes_per_class}};
  }
  if (s.panoptic) {
    const auto& p = *s.panoptic;
    j["panoptic"] = {{"pq", num(p.pq)},
                     {"pq_dagger", num(p.pq_dagger)},
                     {"sq", num(p.sq)},
                     {"rq", num(p.rq)},
                     {"miou", num(p.miou)},
                     {"pq_things", num(p.pq_things)},
                     {"sq_things", num(p.sq_things)},
                     {"rq_things", num(p.rq_things)},
                     {"pq_stuff", num(p.pq_stuff)},
                     {"sq_stuff", num(p.sq_stuff)},
                     {"rq_stuff", num(p.rq_stuff)},
                     {"pq_per_class", perClass(p.pq_per_class)},
                     {"sq_per_class", perClass(p.sq_per_class)},
                     {"rq_per_class", perClass(p.rq_per_class)},
                     {"iou_per_class", perClass(p.iou_per_class)},
                     {"tp", p.tp},
                     {"fp", p.fp},
                     {"fn", p.fn}};
  }
  if (s.mots) {
    const auto& m = *s.mots;
    j["mots"] = {{"motsa", num(m.motsa)},
                 {"smotsa", num(m.smotsa)},
                 {"motsp", num(m.motsp)},
                 {"ptq", num(m.ptq)},
                 {"sptq", num(m.sptq)},
                 {"ptq_things", num(m.ptq_things)},
                 {"ptq_stuff", num(m.ptq_stuff)},
                 {"sptq_things", num(m.sptq_things)},
                 {"sptq_stuff", num(m.sptq_stuff)},
                 {"tp", m.tp},
                 {"fp", m.fp},
                 {"fn", m.fn},
                 {"ids", m.ids},
                 {"soft_ids", perClass(m.soft_ids)},
                 {"precision", perClass(m.precision)},
                 {"recall", perClass(m.recall)},
                 {"motsa_per_class", perClass(m.motsa_per_class)},
                 {"smotsa_per_class", perClass(m.smotsa_per_class)},
                 {"motsp_per_class", perClass(m.motsp_per_class)},
                 {"ptq_per_class", perClass(m.ptq_per_class)},
                 {"sptq_per_class", perClass(m.sptq_per_class)}};
  }
  return j;
}

std::string formatText(const EvalSummary& s) {
  std::ostringstream os;
  os << "pls4d eval: " << s.frames << " frames, " << s.points << " points\n";
  for (const auto& sec : sections(s)) {
    std::vector<std::size_t> w(sec.table[0].size(), 0);
    for (const auto& row : sec.table)
      for (std::size_t i = 0; i < row.size(); ++i) w[i] = std::max(w[i], row[i].size());
    os << "\n" << sec.title << "\n";
    for (const auto& row : sec.table) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        const std::string pad(w[i] - row[i].size(), ' ');
        os << (i == 0 ? row[i] + pad : "  " + pad + row[i]);
      }
      os << "\n";
    }
  }
  return os.str();
}

std::string formatMarkdown(const EvalSummary& s) {
  std::ostringstream os;
  os << "**pls4d eval**: " << s.frames << " frames, " << s.points << " points\n";
  for (const auto& sec : sections(s)) {
    os << "\n### " << sec.title << "\n\n";
    for (std::size_t r = 0; r < sec.table.size(); ++r) {
      os << "|";
      for (const auto& cell : sec.table[r]) os << " " << cell << " |";
      os << "\n";
      if (r == 0) {
        os << "|";
        for (std::size_t i = 0; i < sec.table[r].size(); ++i) os << (i == 0 ? ":---|" : "---:|");
        os << "\n";
      }
    }
  }
  return os.str();
}

void writeReportFiles(const std::filesystem::path& base, const nlohmann::json& json, const std::string& text) {
  writeFileAtomically(base.string() + ".json", json.dump(2) + "\n");
  writeFileAtomically(base.string() + ".txt", text);
}

}  // namespace pls4d::metrics
