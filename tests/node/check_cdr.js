#!/usr/bin/env node
// Decodes one serialized sensor_msgs/msg/PointCloud2 (the 4-byte encapsulation header, then
// CDR, as on the wire and in a bag) with the official ROS 2 Humble definition from
// @foxglove/rosmsg-msgs-common and @foxglove/rosmsg2-serialization; prints the same JSON
// summary of the message as check_mcap.js, and whether Foxglove's MessageWriter, given the
// decoded message, writes the same bytes (but the zero padding to a multiple of 4).
// Exits 1 with a message when it does not decode.
//   node check_cdr.js <file.cdr> [--labels N|all]
"use strict";

const fs = require("fs");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const {
  fail,
  parseArgs,
  officialDefinitions,
  msgTypeName,
  pointCloudSummary,
  sameUpToPadding,
  POINT_CLOUD2,
} = require("./check_mcap.js");

function main() {
  const args = parseArgs(process.argv.slice(2), "usage: node check_cdr.js <file.cdr> [--labels N|all]");
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(args.file));
  } catch (e) {
    fail("cannot read " + args.file + ": " + e.message);
  }
  const definitions = officialDefinitions(msgTypeName(POINT_CLOUD2));
  const reader = new MessageReader(definitions);
  let msg;
  try {
    msg = reader.readMessage(bytes);
  } catch (e) {
    fail(args.file + " does not decode as " + POINT_CLOUD2 + ": " + e.message);
  }
  const summary = Object.assign(
    {
      file: args.file,
      encapsulation: Array.prototype.slice.call(bytes.subarray(0, 4)),
      bytes: bytes.byteLength,
      trailing_bytes: bytes.byteLength - reader.lastReadByteLength(),
      reencoded_equal: sameUpToPadding(new MessageWriter(definitions).writeMessage(msg), bytes),
    },
    pointCloudSummary(msg, args.labels),
  );
  process.stdout.write(JSON.stringify(summary, null, 1) + "\n");
}

main();
