#!/usr/bin/env node
// validate_gltf.js NODE_MODULES FILE.glb: runs the Khronos glTF validator (npm gltf-validator) on
// a file and prints its report as JSON; exit 0 when the report has no errors, 1 otherwise.
"use strict";
const fs = require("fs");
const path = require("path");
const [modules, file] = process.argv.slice(2);
const validator = require(path.join(modules, "gltf-validator"));
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { uri: path.basename(file), maxIssues: 1000 })
  .then((report) => {
    console.log(JSON.stringify(report, null, 1));
    process.exit(report.issues.numErrors === 0 ? 0 : 1);
  })
  .catch((error) => {
    console.error("gltf-validator: " + error);
    process.exit(2);
  });
