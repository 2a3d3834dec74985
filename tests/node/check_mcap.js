#!/usr/bin/env node
// Reads a pls4d MCAP recording with other people's code only (@mcap/core, @foxglove/rosmsg,
// @foxglove/rosmsg2-serialization, @foxglove/rosmsg-msgs-common) and prints a JSON summary:
// what a ROS 2 / Foxglove user would see. Exits 1 with a message on anything malformed.
//   node check_mcap.js <file.mcap> [--labels N|all]
// Both readers run: McapStreamReader (front to back, chunk CRCs) and McapIndexedReader (footer,
// summary CRC, chunk indexes). The data section CRC is checked here with @foxglove/crc.
// Plain CommonJS for Node 18 and later.
"use strict";

const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const { ros2humble } = require("@foxglove/rosmsg-msgs-common");

const POINT_CLOUD2 = "sensor_msgs/msg/PointCloud2";
const INSTANCE_ARRAY = "pls4d_msgs/msg/InstanceArray";

function fail(message) {
  process.stderr.write("check: " + message + "\n");
  process.exit(1);
}

// --labels N|all (default 10) after the positional file argument.
function parseArgs(argv, usage) {
  const args = { file: undefined, labels: 10 };
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === "--labels" && i + 1 < argv.length) {
      const v = argv[++i];
      args.labels = v === "all" ? Infinity : Number(v);
      if (!(args.labels >= 0)) fail("--labels wants a count or 'all', not " + v);
    } else if (args.file === undefined) {
      args.file = argv[i];
    } else {
      fail(usage);
    }
  }
  if (args.file === undefined) fail(usage);
  return args;
}

// The official ROS 2 Humble definitions of `type` ("sensor_msgs/PointCloud2") and of every
// complex type it uses, root first, as MessageReader wants them.
function officialDefinitions(type) {
  const out = [];
  const seen = new Set();
  const visit = (name) => {
    if (seen.has(name)) return;
    seen.add(name);
    const def = ros2humble[name];
    if (def === undefined) fail("no official ros2humble definition of " + name);
    out.push(def);
    for (const f of def.definitions) if (f.isComplex === true) visit(f.type);
  };
  visit(type);
  return out;
}

// "sensor_msgs/msg/PointCloud2" -> "sensor_msgs/PointCloud2" (how .msg texts name types).
function msgTypeName(schemaName) {
  return schemaName.replace("/msg/", "/");
}

// The parts of a field definition that decide the wire format and the constants.
function fieldKey(f) {
  return JSON.stringify([
    f.name,
    f.type,
    f.isArray === true,
    f.arrayLength === undefined ? null : f.arrayLength,
    f.isComplex === true,
    f.isConstant === true,
    f.isConstant === true ? String(f.value) : null,
  ]);
}

// True when the schema text parses to exactly the official Humble definitions (root and every
// dependency; the official set may hold types the text does not use).
function matchesOfficial(parsed, schemaName) {
  const mismatches = [];
  for (const def of parsed) {
    const name = def.name === undefined ? msgTypeName(schemaName) : def.name;
    const official = ros2humble[name];
    if (official === undefined) {
      mismatches.push(name + ": not in ros2humble");
      continue;
    }
    const ours = def.definitions.map(fieldKey).join("\n");
    const theirs = official.definitions.map(fieldKey).join("\n");
    if (ours !== theirs) mismatches.push(name + ": ours\n" + ours + "\nofficial\n" + theirs);
  }
  return mismatches;
}

// True when `ours` is `written` followed by fewer than 4 zeros: the padding to a multiple of 4
// that rmw_cyclonedds adds and Foxglove's MessageWriter does not.
function sameUpToPadding(written, ours) {
  const pad = ours.byteLength - written.byteLength;
  if (pad < 0 || pad > 3) return false;
  for (let i = written.byteLength; i < ours.byteLength; ++i) if (ours[i] !== 0) return false;
  return Buffer.from(written).equals(Buffer.from(ours.subarray(0, written.byteLength)));
}

// Typed arrays and bigints as plain JSON, for comparing two decodes.
function canonical(value) {
  return JSON.stringify(value, (_k, v) => {
    if (typeof v === "bigint") return v.toString();
    if (ArrayBuffer.isView(v)) return Array.prototype.slice.call(v);
    return v;
  });
}

function pointCloudSummary(msg, maxLabels) {
  const fields = msg.fields.map((f) => ({ name: f.name, offset: f.offset, datatype: f.datatype, count: f.count }));
  const label = msg.fields.find((f) => f.name === "label");
  const labels = [];
  if (label !== undefined && msg.point_step > 0) {
    const data = msg.data;
    const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
    const points = Math.floor(data.byteLength / msg.point_step);
    for (let i = 0; i < points && labels.length < maxLabels; ++i)
      labels.push(view.getUint32(i * msg.point_step + label.offset, !msg.is_bigendian));
  }
  return {
    stamp: { sec: msg.header.stamp.sec, nanosec: msg.header.stamp.nanosec },
    frame_id: msg.header.frame_id,
    height: msg.height,
    width: msg.width,
    point_step: msg.point_step,
    row_step: msg.row_step,
    data_bytes: msg.data.byteLength,
    is_bigendian: msg.is_bigendian,
    is_dense: msg.is_dense,
    fields: fields,
    labels: labels,
  };
}

function instancesSummary(msg) {
  return {
    stamp: { sec: msg.header.stamp.sec, nanosec: msg.header.stamp.nanosec },
    frame_id: msg.header.frame_id,
    sequence_id: msg.sequence_id,
    frame: msg.frame,
    count: msg.instances.length,
    ids: msg.instances.map((i) => i.track_id),
    semantic_ids: msg.instances.map((i) => i.semantic_id),
    point_counts: msg.instances.map((i) => i.point_count),
    has_velocity: msg.instances.map((i) => i.has_velocity),
    centroids: msg.instances.map((i) => Array.prototype.slice.call(i.centroid)),
  };
}

function streamRecords(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()) !== undefined; ) records.push(r);
  if (!reader.done()) fail("the stream reader stopped before the footer and closing magic (truncated file?)");
  return records;
}

async function indexedReader(bytes) {
  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  return McapIndexedReader.Initialize({ readable });
}

async function main() {
  const args = parseArgs(process.argv.slice(2), "usage: node check_mcap.js <file.mcap> [--labels N|all]");
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(args.file));
  } catch (e) {
    fail("cannot read " + args.file + ": " + e.message);
  }

  let records;
  let indexed;
  try {
    records = streamRecords(bytes);
    indexed = await indexedReader(bytes);
  } catch (e) {
    fail(args.file + ": " + e.message);
  }
  const header = records.find((r) => r.type === "Header");
  const dataEnd = records.find((r) => r.type === "DataEnd");
  if (dataEnd === undefined) fail("no DataEnd record");
  let dataCrcOk = null;  // null: the writer did not compute it (0)
  if (dataEnd.dataSectionCrc !== 0)
    dataCrcOk = crc32(bytes.subarray(0, Number(indexed.dataEndOffset))) === dataEnd.dataSectionCrc;

  const streamMessages = records.filter((r) => r.type === "Message");
  const indexedMessages = [];
  try {
    for await (const m of indexed.readMessages({ validateCrcs: true })) indexedMessages.push(m);
  } catch (e) {
    fail(args.file + ": indexed read: " + e.message);
  }
  if (indexedMessages.length !== streamMessages.length)
    fail(
      "the indexed reader finds " + indexedMessages.length + " messages, the stream reader " + streamMessages.length,
    );

  const schemas = new Map();
  const channels = new Map();
  for (const r of records) {
    if (r.type === "Schema") schemas.set(r.id, r);
    if (r.type === "Channel") channels.set(r.id, r);
  }

  const topics = {};
  for (const channel of channels.values()) {
    const schema = schemas.get(channel.schemaId);
    if (schema === undefined) fail("channel " + channel.topic + " has no schema");
    if (schema.encoding !== "ros2msg") fail("schema " + schema.name + " is " + schema.encoding + ", not ros2msg");
    if (channel.messageEncoding !== "cdr") fail(channel.topic + " is " + channel.messageEncoding + ", not cdr");
    let parsed;
    try {
      parsed = parse(new TextDecoder().decode(schema.data), { ros2: true });
    } catch (e) {
      fail("schema " + schema.name + " does not parse: " + e.message);
    }
    const reader = new MessageReader(parsed);
    const writer = new MessageWriter(parsed);
    const topic = {
      schema: schema.name,
      schema_encoding: schema.encoding,
      message_encoding: channel.messageEncoding,
      metadata: Object.fromEntries(channel.metadata),
      statistics_count: indexed.statistics
        ? Number(indexed.statistics.channelMessageCounts.get(channel.id) || 0)
        : null,
      count: 0,
      trailing_bytes: 0,
      // Foxglove's MessageWriter writes each decoded message back to the same bytes (but the padding).
      reencoded_equal: true,
      sizes_multiple_of_4: true,
      messages: [],
    };
    let official;
    if (schema.name === POINT_CLOUD2) {
      const mismatches = matchesOfficial(parsed, schema.name);
      topic.schema_matches_ros2humble = mismatches.length === 0;
      if (mismatches.length > 0) topic.schema_mismatches = mismatches;
      official = new MessageReader(officialDefinitions(msgTypeName(POINT_CLOUD2)));
      topic.official_decode_equal = true;
    }
    for (const m of streamMessages) {
      if (m.channelId !== channel.id) continue;
      ++topic.count;
      let msg;
      try {
        msg = reader.readMessage(m.data);
      } catch (e) {
        fail(channel.topic + " message " + topic.count + " does not decode with its schema: " + e.message);
      }
      topic.trailing_bytes += m.data.byteLength - reader.lastReadByteLength();
      if (!sameUpToPadding(writer.writeMessage(msg), m.data)) topic.reencoded_equal = false;
      if (m.data.byteLength % 4 !== 0) topic.sizes_multiple_of_4 = false;
      let entry = { log_time: m.logTime.toString(), publish_time: m.publishTime.toString(), sequence: m.sequence };
      if (schema.name === POINT_CLOUD2) {
        let theirs;
        try {
          theirs = official.readMessage(m.data);
        } catch (e) {
          fail(channel.topic + " message " + topic.count + " does not decode with ros2humble: " + e.message);
        }
        if (canonical(theirs) !== canonical(msg)) topic.official_decode_equal = false;
        entry = Object.assign(entry, pointCloudSummary(msg, args.labels));
      } else if (schema.name === INSTANCE_ARRAY) {
        entry = Object.assign(entry, instancesSummary(msg));
      }
      topic.messages.push(entry);
    }
    topics[channel.topic] = topic;
  }

  const summary = {
    file: args.file,
    profile: header ? header.profile : null,
    library: header ? header.library : null,
    message_count: streamMessages.length,
    indexed_message_count: indexedMessages.length,
    statistics_message_count: indexed.statistics ? Number(indexed.statistics.messageCount) : null,
    chunk_indexes: indexed.chunkIndexes.length,
    summary_crc: indexed.footer.summaryCrc,
    data_section_crc_ok: dataCrcOk,
    topics: topics,
  };
  process.stdout.write(JSON.stringify(summary, null, 1) + "\n");
}

module.exports = {
  fail,
  parseArgs,
  officialDefinitions,
  msgTypeName,
  pointCloudSummary,
  sameUpToPadding,
  POINT_CLOUD2,
};

if (require.main === module) {
  main().catch((e) => fail(e && e.stack ? e.stack : String(e)));
}
