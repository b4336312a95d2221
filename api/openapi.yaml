{
  "components": {
    "parameters": {
      "RunId": {
        "in": "path",
        "name": "id",
        "required": true,
        "schema": {
          "$ref": "#/components/schemas/RunId"
        }
      },
      "SweepId": {
        "description": "a sweep's id (the same form as a run's)",
        "in": "path",
        "name": "id",
        "required": true,
        "schema": {
          "$ref": "#/components/schemas/RunId"
        }
      }
    },
    "responses": {
      "HeadersTooLarge": {
        "content": {
          "application/problem+json": {
            "schema": {
              "$ref": "#/components/schemas/Problem"
            }
          }
        },
        "description": "the request headers are larger than the server takes; any request can get it"
      },
      "Problem": {
        "content": {
          "application/problem+json": {
            "schema": {
              "$ref": "#/components/schemas/Problem"
            }
          }
        },
        "description": "an error"
      },
      "RetryLater": {
        "content": {
          "application/problem+json": {
            "schema": {
              "$ref": "#/components/schemas/Problem"
            }
          }
        },
        "description": "retry after the given number of seconds",
        "headers": {
          "Retry-After": {
            "schema": {
              "minimum": 1,
              "type": "integer"
            }
          }
        }
      }
    },
    "schemas": {
      "Ack": {
        "properties": {
          "id": {
            "type": "string"
          },
          "t": {
            "type": "number"
          },
          "type": {
            "const": "ack"
          }
        },
        "required": [
          "type",
          "t"
        ],
        "type": "object"
      },
      "Axis": {
        "enum": [
          "x",
          "y",
          "z",
          "phi",
          "theta",
          "psi"
        ],
        "type": "string"
      },
      "Broadcast": {
        "additionalProperties": false,
        "properties": {
          "acks": {
            "items": {
              "additionalProperties": false,
              "properties": {
                "command": {
                  "type": "string"
                },
                "detail": {
                  "description": "why it was not (not ok)",
                  "type": "string"
                },
                "ok": {
                  "type": "boolean"
                },
                "run": {
                  "$ref": "#/components/schemas/RunId"
                },
                "t": {
                  "description": "the simulated time it was applied at [s] (ok)",
                  "type": "number"
                }
              },
              "required": [
                "run",
                "ok",
                "command"
              ],
              "type": "object"
            },
            "type": "array"
          },
          "sent": {
            "description": "runs that applied the command",
            "minimum": 0,
            "type": "integer"
          }
        },
        "required": [
          "sent",
          "acks"
        ],
        "type": "object"
      },
      "ClassTile": {
        "additionalProperties": false,
        "properties": {
          "controller": {
            "type": "string"
          },
          "id": {
            "$ref": "#/components/schemas/RunId"
          },
          "name": {
            "type": "string"
          },
          "owner": {
            "description": "who launched it (students mode), or null",
            "oneOf": [
              {
                "type": "null"
              },
              {
                "properties": {
                  "id": {
                    "type": "string"
                  },
                  "name": {
                    "type": "string"
                  }
                },
                "required": [
                  "id",
                  "name"
                ],
                "type": "object"
              }
            ]
          },
          "pace": {
            "minimum": 0,
            "type": "number"
          },
          "paused": {
            "type": "boolean"
          },
          "position_m": {
            "oneOf": [
              {
                "type": "null"
              },
              {
                "properties": {
                  "x": {
                    "type": "number"
                  },
                  "y": {
                    "type": "number"
                  },
                  "z": {
                    "type": "number"
                  }
                },
                "required": [
                  "x",
                  "y",
                  "z"
                ],
                "type": "object"
              }
            ]
          },
          "progress": {
            "maximum": 1,
            "minimum": 0,
            "type": "number"
          },
          "queue_position": {
            "description": "its place in the queue, while queued (when the server reports one)",
            "minimum": 1,
            "type": "integer"
          },
          "scenario": {
            "type": "string"
          },
          "status": {
            "enum": [
              "queued",
              "running"
            ],
            "type": "string"
          },
          "t": {
            "description": "simulated time reached [s]",
            "type": "number"
          },
          "trace": {
            "additionalProperties": false,
            "description": "the x-y path of the last `window` simulated seconds and its reference, at most `points` rows evenly spaced, the latest row last; rounded to 1 mm and 1 ms",
            "properties": {
              "t": {
                "items": {
                  "type": "number"
                },
                "type": "array"
              },
              "x": {
                "items": {
                  "type": "number"
                },
                "type": "array"
              },
              "x_ref": {
                "items": {
                  "type": "number"
                },
                "type": "array"
              },
              "y": {
                "items": {
                  "type": "number"
                },
                "type": "array"
              },
              "y_ref": {
                "items": {
                  "type": "number"
                },
                "type": "array"
              }
            },
            "required": [
              "t",
              "x",
              "y",
              "x_ref",
              "y_ref"
            ],
            "type": "object"
          },
          "tracking_error_axes_m": {
            "description": "p - p_ref per axis [m]",
            "oneOf": [
              {
                "type": "null"
              },
              {
                "properties": {
                  "x": {
                    "type": "number"
                  },
                  "y": {
                    "type": "number"
                  },
                  "z": {
                    "type": "number"
                  }
                },
                "required": [
                  "x",
                  "y",
                  "z"
                ],
                "type": "object"
              }
            ]
          },
          "tracking_error_m": {
            "description": "|p - p_ref| [m] at the latest recorded row; null before the first",
            "minimum": 0,
            "type": [
              "number",
              "null"
            ]
          }
        },
        "required": [
          "id",
          "name",
          "owner",
          "scenario",
          "controller",
          "status",
          "paused",
          "pace",
          "t",
          "progress",
          "tracking_error_m",
          "tracking_error_axes_m",
          "position_m",
          "trace"
        ],
        "type": "object"
      },
      "ClassView": {
        "additionalProperties": false,
        "properties": {
          "count": {
            "minimum": 0,
            "type": "integer"
          },
          "runs": {
            "items": {
              "$ref": "#/components/schemas/ClassTile"
            },
            "type": "array"
          }
        },
        "required": [
          "count",
          "runs"
        ],
        "type": "object"
      },
      "ClientMessage": {
        "oneOf": [
          {
            "$ref": "#/components/schemas/Command"
          },
          {
            "$ref": "#/components/schemas/InternalsRequest"
          }
        ]
      },
      "Command": {
        "additionalProperties": false,
        "description": "A live command (WebSocket, or the body of POST /api/runs/{id}/commands, where type may be left out).",
        "properties": {
          "accel": {
            "items": {
              "type": "number"
            },
            "maxItems": 3,
            "minItems": 3,
            "type": "array"
          },
          "blend": {
            "exclusiveMinimum": 0,
            "type": "number"
          },
          "command": {
            "enum": [
              "setpoint",
              "pause",
              "resume",
              "pace",
              "gust",
              "fault",
              "mass"
            ],
            "type": "string"
          },
          "duration": {
            "exclusiveMinimum": 0,
            "type": "number"
          },
          "effectiveness": {
            "maximum": 1,
            "minimum": 0,
            "type": "number"
          },
          "id": {
            "maxLength": 200,
            "type": "string"
          },
          "known_to_allocator": {
            "type": "boolean"
          },
          "psi": {
            "type": "number"
          },
          "rotor": {
            "maximum": 8,
            "minimum": 1,
            "type": "integer"
          },
          "scale": {
            "exclusiveMinimum": 0,
            "type": "number"
          },
          "type": {
            "const": "command"
          },
          "value": {
            "minimum": 0,
            "type": "number"
          },
          "x": {
            "type": "number"
          },
          "y": {
            "type": "number"
          },
          "z": {
            "type": "number"
          }
        },
        "required": [
          "command"
        ],
        "type": "object"
      },
      "CommandError": {
        "properties": {
          "detail": {
            "type": "string"
          },
          "id": {
            "type": [
              "string",
              "null"
            ]
          },
          "type": {
            "const": "error"
          }
        },
        "required": [
          "type",
          "detail"
        ],
        "type": "object"
      },
      "Compare": {
        "properties": {
          "ids": {
            "items": {
              "type": "string"
            },
            "type": "array"
          },
          "metrics": {
            "additionalProperties": {
              "type": "array"
            },
            "description": "each metric (path like rmse/x) with one value per run, in the order of ids",
            "type": "object"
          },
          "runs": {
            "items": {
              "type": "object"
            },
            "type": "array"
          }
        },
        "required": [
          "ids",
          "runs",
          "metrics"
        ],
        "type": "object"
      },
      "Controllers": {
        "properties": {
          "controllers": {
            "items": {
              "properties": {
                "config": {
                  "$ref": "#/components/schemas/RunConfig/properties/controller"
                },
                "type": {
                  "enum": [
                    "it2_adaptive",
                    "t1_adaptive",
                    "smc",
                    "pid"
                  ],
                  "type": "string"
                }
              },
              "required": [
                "type",
                "config"
              ],
              "type": "object"
            },
            "type": "array"
          }
        },
        "required": [
          "controllers"
        ],
        "type": "object"
      },
      "Event": {
        "properties": {
          "detail": {
            "type": "string"
          },
          "kind": {
            "type": "string"
          },
          "t": {
            "description": "simulation time [s]",
            "type": "number"
          }
        },
        "required": [
          "t",
          "kind"
        ],
        "type": "object"
      },
      "EventCounts": {
        "additionalProperties": {
          "minimum": 1,
          "type": "integer"
        },
        "description": "how many events of each kind the run had (gust, fault, mass, setpoint, variation, pause, resume, pace: scheduled faults and variations and applied commands alike), only the kinds it had: {} for none",
        "type": "object"
      },
      "FieldError": {
        "additionalProperties": false,
        "description": "one bad input: a field of the request body (pointer) or a query parameter (parameter), never both",
        "oneOf": [
          {
            "not": {
              "required": [
                "parameter"
              ]
            },
            "required": [
              "pointer"
            ]
          },
          {
            "not": {
              "required": [
                "pointer"
              ]
            },
            "required": [
              "parameter"
            ]
          }
        ],
        "properties": {
          "detail": {
            "description": "why, without the name: what is wanted and what was given",
            "type": "string"
          },
          "parameter": {
            "description": "the query parameter's name, as in the request (limit, cursor, format, ...)",
            "type": "string"
          },
          "pointer": {
            "description": "RFC 6901 JSON Pointer into the request body (or the WebSocket message); empty for the whole document",
            "type": "string"
          }
        },
        "required": [
          "detail"
        ],
        "type": "object"
      },
      "Flight": {
        "properties": {
          "case": {
            "minimum": 0,
            "type": "integer"
          },
          "config": {
            "description": "its run config: POST it to /api/runs to fly it again with full telemetry",
            "type": "object"
          },
          "controller": {
            "type": "string"
          },
          "controller_index": {
            "minimum": 0,
            "type": "integer"
          },
          "error": {
            "type": [
              "string",
              "null"
            ]
          },
          "metrics": {
            "additionalProperties": {
              "type": [
                "number",
                "null"
              ]
            },
            "type": "object"
          },
          "params": {
            "description": "pointer -> value",
            "type": "object"
          },
          "run_id": {
            "description": "the run of its kept telemetry",
            "type": [
              "string",
              "null"
            ]
          },
          "sim_time": {
            "description": "[s]",
            "type": "number"
          },
          "status": {
            "enum": [
              "completed",
              "diverged",
              "grounded",
              "crashed"
            ],
            "type": "string"
          },
          "success": {
            "type": "boolean"
          }
        },
        "required": [
          "case",
          "controller",
          "controller_index",
          "params",
          "status",
          "success",
          "sim_time",
          "metrics",
          "error",
          "run_id"
        ],
        "type": "object"
      },
      "Health": {
        "properties": {
          "accepting": {
            "type": "boolean"
          },
          "active_runs": {
            "type": "integer"
          },
          "admission": {
            "description": "admission by the CPU a run needs: paced runs claim pace × their kind's cost of the budget; pace-0 runs and sweep chains share the batch slots (one per worker)",
            "properties": {
              "batch_allowed": {
                "type": "integer"
              },
              "batch_running": {
                "description": "batch slots held",
                "type": "integer"
              },
              "batch_runs": {
                "type": "integer"
              },
              "chains_parked": {
                "type": "integer"
              },
              "chains_running": {
                "type": "integer"
              },
              "cpu_budget": {
                "description": "CPU the paced runs may claim [cores]",
                "type": "number"
              },
              "learned_costs": {
                "items": {
                  "properties": {
                    "cpu_per_sim_second": {
                      "type": "number"
                    },
                    "kind": {
                      "description": "controller/estimator/sensors[/fdi] @ dt_control",
                      "type": "string"
                    },
                    "samples": {
                      "type": "integer"
                    }
                  },
                  "required": [
                    "kind",
                    "cpu_per_sim_second",
                    "samples"
                  ],
                  "type": "object"
                },
                "type": "array"
              },
              "paced_in_use": {
                "description": "claimed by the running paced runs [cores]",
                "type": "number"
              },
              "paced_runs": {
                "type": "integer"
              },
              "queued_batch": {
                "type": "integer"
              },
              "queued_paced": {
                "type": "integer"
              },
              "run_cost_prior": {
                "description": "CPU-seconds per simulated second at dt_control 1 ms of a kind not yet measured",
                "type": "number"
              }
            },
            "type": "object"
          },
          "busy_workers": {
            "type": "integer"
          },
          "git_commit": {
            "type": "string"
          },
          "queue_depth": {
            "type": "integer"
          },
          "status": {
            "const": "ok"
          },
          "version": {
            "type": "string"
          },
          "workers": {
            "type": "integer"
          }
        },
        "required": [
          "status",
          "version",
          "workers",
          "queue_depth"
        ],
        "type": "object"
      },
      "Internals": {
        "description": "One subsystem's insides at one control step (the README's Controller internals). The same object is GET /api/runs/{id}/internals (with run), what octosim run --internals AXIS --at T prints, and the WebSocket internals message (with type).",
        "properties": {
          "axis": {
            "$ref": "#/components/schemas/Axis"
          },
          "c": {
            "$ref": "#/components/schemas/NumberOrNull",
            "description": "the surface slope; null for pid"
          },
          "controller": {
            "enum": [
              "it2_adaptive",
              "t1_adaptive",
              "smc",
              "pid"
            ],
            "type": "string"
          },
          "e": {
            "$ref": "#/components/schemas/NumberOrNull"
          },
          "e_dot": {
            "$ref": "#/components/schemas/NumberOrNull"
          },
          "firing": {
            "description": "the true products of the grades",
            "properties": {
              "lower": {
                "$ref": "#/components/schemas/Rules49"
              },
              "upper": {
                "$ref": "#/components/schemas/Rules49"
              }
            },
            "required": [
              "lower",
              "upper"
            ],
            "type": "object"
          },
          "fou": {
            "properties": {
              "delta": {
                "$ref": "#/components/schemas/NumberOrNull"
              },
              "kind": {
                "enum": [
                  "scaled",
                  "uncertain_sigma",
                  "uncertain_mean",
                  "type1"
                ],
                "type": "string"
              }
            },
            "required": [
              "kind",
              "delta"
            ],
            "type": "object"
          },
          "hitting": {
            "properties": {
              "beta": {
                "$ref": "#/components/schemas/NumberOrNull"
              },
              "eta": {
                "$ref": "#/components/schemas/NumberOrNull"
              },
              "t1flc": {
                "$ref": "#/components/schemas/NumberOrNull"
              },
              "term": {
                "$ref": "#/components/schemas/NumberOrNull"
              }
            },
            "required": [
              "eta",
              "beta",
              "t1flc",
              "term"
            ],
            "type": "object"
          },
          "inputs": {
            "items": {
              "properties": {
                "centers": {
                  "$ref": "#/components/schemas/Sets7"
                },
                "grades": {
                  "properties": {
                    "lower": {
                      "$ref": "#/components/schemas/Sets7"
                    },
                    "upper": {
                      "$ref": "#/components/schemas/Sets7"
                    }
                  },
                  "required": [
                    "lower",
                    "upper"
                  ],
                  "type": "object"
                },
                "name": {
                  "type": "string"
                },
                "sigma": {
                  "$ref": "#/components/schemas/NumberOrNull"
                },
                "unit": {
                  "type": "string"
                },
                "value": {
                  "$ref": "#/components/schemas/NumberOrNull"
                }
              },
              "required": [
                "name",
                "unit",
                "value",
                "centers",
                "sigma",
                "grades"
              ],
              "type": "object"
            },
            "maxItems": 2,
            "minItems": 2,
            "type": "array"
          },
          "projection": {
            "properties": {
              "g_frozen": {
                "type": "boolean"
              },
              "theta_F_at_bound": {
                "maximum": 98,
                "minimum": 0,
                "type": "integer"
              },
              "theta_g_at_bound": {
                "maximum": 98,
                "minimum": 0,
                "type": "integer"
              }
            },
            "required": [
              "g_frozen",
              "theta_g_at_bound",
              "theta_F_at_bound"
            ],
            "type": "object"
          },
          "run": {
            "$ref": "#/components/schemas/RunId"
          },
          "s": {
            "$ref": "#/components/schemas/NumberOrNull",
            "description": "s = e_dot + c e; null for pid"
          },
          "step": {
            "minimum": 0,
            "type": "integer"
          },
          "t": {
            "description": "simulated time of the control step [s], step · dt_control: a telemetry row's t when the step was recorded",
            "type": "number"
          },
          "terms": {
            "additionalProperties": {
              "$ref": "#/components/schemas/NumberOrNull"
            },
            "description": "smc and pid only: their named terms",
            "type": "object"
          },
          "theta_F": {
            "properties": {
              "left": {
                "$ref": "#/components/schemas/Rules49"
              },
              "right": {
                "$ref": "#/components/schemas/Rules49"
              }
            },
            "required": [
              "left",
              "right"
            ],
            "type": "object"
          },
          "theta_g": {
            "properties": {
              "left": {
                "$ref": "#/components/schemas/Rules49"
              },
              "right": {
                "$ref": "#/components/schemas/Rules49"
              }
            },
            "required": [
              "left",
              "right"
            ],
            "type": "object"
          },
          "type": {
            "const": "internals"
          },
          "type_reduced": {
            "properties": {
              "F": {
                "$ref": "#/components/schemas/TypeReduced"
              },
              "g": {
                "$ref": "#/components/schemas/TypeReduced"
              }
            },
            "required": [
              "F",
              "g"
            ],
            "type": "object"
          },
          "u": {
            "$ref": "#/components/schemas/NumberOrNull",
            "description": "the subsystem's control as computed this step"
          }
        },
        "required": [
          "axis",
          "controller",
          "t",
          "step",
          "e",
          "e_dot",
          "s",
          "c",
          "u"
        ],
        "type": "object"
      },
      "InternalsRequest": {
        "additionalProperties": false,
        "description": "WebSocket only: ask for one axis's controller internals (thinned to at most 10 Hz of wall-clock time), or stop them with null. Needs no token. Answered with an Ack (command internals) or a CommandError.",
        "properties": {
          "axis": {
            "oneOf": [
              {
                "$ref": "#/components/schemas/Axis"
              },
              {
                "type": "null"
              }
            ]
          },
          "id": {
            "type": [
              "string",
              "number"
            ]
          },
          "type": {
            "const": "internals"
          }
        },
        "required": [
          "type",
          "axis"
        ],
        "type": "object"
      },
      "Labels": {
        "additionalProperties": false,
        "description": "the one label table: every metric a run report can hold and every run-config field, with a human label and its unit (\"1\" a fraction, \"\" a plain number or count)",
        "properties": {
          "fields": {
            "description": "every leaf run-config field by its JSON Pointer (a list item's index is *)",
            "items": {
              "additionalProperties": false,
              "properties": {
                "label": {
                  "type": "string"
                },
                "meaning": {
                  "type": "string"
                },
                "pointer": {
                  "type": "string"
                },
                "unit": {
                  "type": "string"
                }
              },
              "required": [
                "pointer",
                "label",
                "unit",
                "meaning"
              ],
              "type": "object"
            },
            "type": "array"
          },
          "metric_families": {
            "description": "the README's metric list, a row each",
            "items": {
              "additionalProperties": false,
              "properties": {
                "label": {
                  "type": "string"
                },
                "meaning": {
                  "type": "string"
                },
                "name": {
                  "type": "string"
                },
                "units": {
                  "description": "the units of all its axes, for people",
                  "type": "string"
                }
              },
              "required": [
                "name",
                "label",
                "units",
                "meaning"
              ],
              "type": "object"
            },
            "type": "array"
          },
          "metrics": {
            "description": "one per metric path, as a sweep's metrics name them (rmse/x, estimation/nees_mean_bounds/0)",
            "items": {
              "additionalProperties": false,
              "properties": {
                "family": {
                  "type": "string"
                },
                "label": {
                  "type": "string"
                },
                "meaning": {
                  "type": "string"
                },
                "path": {
                  "type": "string"
                },
                "unit": {
                  "type": "string"
                }
              },
              "required": [
                "path",
                "family",
                "label",
                "unit",
                "meaning"
              ],
              "type": "object"
            },
            "type": "array"
          }
        },
        "required": [
          "metric_families",
          "metrics",
          "fields"
        ],
        "type": "object"
      },
      "Lesson": {
        "additionalProperties": false,
        "properties": {
          "goal": {
            "type": "string"
          },
          "id": {
            "type": "string"
          },
          "knobs": {
            "items": {
              "additionalProperties": false,
              "description": "a number the student may change before launching",
              "properties": {
                "label": {
                  "type": "string"
                },
                "pointer": {
                  "description": "JSON Pointer into the run's config",
                  "type": "string"
                },
                "run": {
                  "type": "string"
                },
                "value": {
                  "description": "its value in the complete config",
                  "type": "number"
                }
              },
              "required": [
                "run",
                "pointer",
                "label",
                "value"
              ],
              "type": "object"
            },
            "maxItems": 8,
            "type": "array"
          },
          "order": {
            "type": "number"
          },
          "questions": {
            "items": {
              "additionalProperties": false,
              "properties": {
                "answer": {
                  "description": "a template over the runs' metrics and events (lessons/README.md), filled in by the dashboard",
                  "type": "string"
                },
                "question": {
                  "type": "string"
                }
              },
              "required": [
                "question",
                "answer"
              ],
              "type": "object"
            },
            "maxItems": 3,
            "minItems": 3,
            "type": "array"
          },
          "runs": {
            "items": {
              "additionalProperties": false,
              "properties": {
                "complete": {
                  "$ref": "#/components/schemas/RunConfig",
                  "description": "the same, complete: what POST /api/runs flies"
                },
                "config": {
                  "description": "the run as the lesson's file gives it: a scenario and the fields it changes (a RunConfig)",
                  "type": "object"
                },
                "key": {
                  "description": "the run's name in the answers' templates",
                  "type": "string"
                },
                "label": {
                  "type": "string"
                }
              },
              "required": [
                "key",
                "label",
                "config",
                "complete"
              ],
              "type": "object"
            },
            "maxItems": 8,
            "minItems": 1,
            "type": "array"
          },
          "title": {
            "type": "string"
          },
          "watch": {
            "description": "the dashboard panels to watch (their data-panel names)",
            "items": {
              "type": "string"
            },
            "type": "array"
          }
        },
        "required": [
          "id",
          "title",
          "goal",
          "runs",
          "knobs",
          "watch",
          "questions"
        ],
        "type": "object"
      },
      "LessonList": {
        "additionalProperties": false,
        "properties": {
          "lessons": {
            "items": {
              "$ref": "#/components/schemas/LessonSummary"
            },
            "type": "array"
          },
          "problems": {
            "items": {
              "$ref": "#/components/schemas/LessonProblem"
            },
            "type": "array"
          }
        },
        "required": [
          "lessons",
          "problems"
        ],
        "type": "object"
      },
      "LessonProblem": {
        "additionalProperties": false,
        "description": "why a lesson file was left out",
        "properties": {
          "detail": {
            "type": "string"
          },
          "file": {
            "description": "its name in the lessons folder",
            "type": "string"
          },
          "pointer": {
            "description": "the field (JSON Pointer in the file), empty for the whole file",
            "type": "string"
          }
        },
        "required": [
          "file",
          "pointer",
          "detail"
        ],
        "type": "object"
      },
      "LessonSummary": {
        "additionalProperties": false,
        "properties": {
          "goal": {
            "description": "what the student learns, in two sentences",
            "type": "string"
          },
          "id": {
            "description": "the lesson file's name without .json",
            "pattern": "^[a-z0-9][a-z0-9_-]{0,63}$",
            "type": "string"
          },
          "order": {
            "description": "its place in the list (lessons are listed by order, then id)",
            "type": "number"
          },
          "title": {
            "type": "string"
          }
        },
        "required": [
          "id",
          "title",
          "goal",
          "order"
        ],
        "type": "object"
      },
      "Links": {
        "additionalProperties": false,
        "properties": {
          "cancel": {
            "type": "string"
          },
          "commands": {
            "type": "string"
          },
          "self": {
            "type": "string"
          },
          "stream": {
            "type": "string"
          },
          "telemetry": {
            "type": "string"
          }
        },
        "type": "object"
      },
      "Metrics": {
        "description": "The run's metrics (docs/model.md §10, README \"Metrics\"): rmse, iae, ise, itae, max_abs_error, settling_time, overshoot (per axis), max_tilt, min_thrust, max_thrust, chattering, chattering_commanded, chattering_applied, thrust_mean, thrust_rms_from_hover, saturation_fraction, effort, energy, ghat, steps, wall_time_s (wall clock from start to end, pacing included), compute_time_s (stepping), cpu_time_s, realtime_factor (simulated time / wall_time_s); with an estimator, estimation; with fault detection, fdi; and verdict, the judge's (true plant): cause (infeasible, saturated, grounded, unstable or null), infeasible_at, margin_at_infeasible, capacity_at_infeasible, min_margin, min_margin_at, longest_saturation, saturated_at, saturated_for",
        "type": "object"
      },
      "NumberOrNull": {
        "description": "null when not finite",
        "type": [
          "number",
          "null"
        ]
      },
      "Owner": {
        "additionalProperties": false,
        "description": "the student who created it (serve --students), by the id and the name of their identity then; null for no owner: the teacher's, or a server not in students mode",
        "properties": {
          "id": {
            "$ref": "#/components/schemas/StudentId"
          },
          "name": {
            "minLength": 1,
            "type": "string"
          }
        },
        "required": [
          "id",
          "name"
        ],
        "type": [
          "object",
          "null"
        ]
      },
      "Problem": {
        "properties": {
          "detail": {
            "type": "string"
          },
          "errors": {
            "items": {
              "$ref": "#/components/schemas/FieldError"
            },
            "type": "array"
          },
          "id": {
            "description": "the command id, for a refused command",
            "type": "string"
          },
          "status": {
            "maximum": 599,
            "minimum": 400,
            "type": "integer"
          },
          "title": {
            "type": "string"
          },
          "type": {
            "type": "string"
          }
        },
        "required": [
          "type",
          "title",
          "status",
          "detail"
        ],
        "type": "object"
      },
      "Quantiles": {
        "description": "over the flights whose value is defined; null for what n does not define. In a sweep's aggregates, missing counts the completed flights whose run report lacks the metric or holds null (fdi/* without fdi.enabled, estimation/* without an estimator, settling_time without a step)",
        "properties": {
          "max": {
            "type": [
              "number",
              "null"
            ]
          },
          "mean": {
            "type": [
              "number",
              "null"
            ]
          },
          "min": {
            "type": [
              "number",
              "null"
            ]
          },
          "missing": {
            "minimum": 0,
            "type": "integer"
          },
          "n": {
            "type": "integer"
          },
          "p25": {
            "type": [
              "number",
              "null"
            ]
          },
          "p5": {
            "type": [
              "number",
              "null"
            ]
          },
          "p50": {
            "type": [
              "number",
              "null"
            ]
          },
          "p75": {
            "type": [
              "number",
              "null"
            ]
          },
          "p95": {
            "type": [
              "number",
              "null"
            ]
          },
          "sd": {
            "type": [
              "number",
              "null"
            ]
          }
        },
        "required": [
          "n",
          "mean",
          "sd",
          "min",
          "p5",
          "p25",
          "p50",
          "p75",
          "p95",
          "max"
        ],
        "type": "object"
      },
      "Rules49": {
        "description": "one per rule; rule (i, j) at 7 i + j, i the set of input 0, j that of input 1",
        "items": {
          "$ref": "#/components/schemas/NumberOrNull"
        },
        "maxItems": 49,
        "minItems": 49,
        "type": "array"
      },
      "Run": {
        "properties": {
          "columns": {
            "items": {
              "type": "string"
            },
            "type": "array"
          },
          "config": {
            "$ref": "#/components/schemas/RunConfig"
          },
          "config_hash": {
            "type": "string"
          },
          "controller": {
            "type": "string"
          },
          "error": {
            "type": [
              "string",
              "null"
            ]
          },
          "event_counts": {
            "$ref": "#/components/schemas/EventCounts"
          },
          "events": {
            "items": {
              "$ref": "#/components/schemas/Event"
            },
            "type": "array"
          },
          "git_commit": {
            "type": "string"
          },
          "id": {
            "$ref": "#/components/schemas/RunId"
          },
          "links": {
            "$ref": "#/components/schemas/Links"
          },
          "metrics": {
            "oneOf": [
              {
                "$ref": "#/components/schemas/Metrics"
              },
              {
                "type": "null"
              }
            ]
          },
          "name": {
            "type": "string"
          },
          "owner": {
            "$ref": "#/components/schemas/Owner"
          },
          "pace": {
            "type": "number"
          },
          "paused": {
            "type": "boolean"
          },
          "progress": {
            "maximum": 1,
            "minimum": 0,
            "type": "number"
          },
          "queue_position": {
            "description": "1-based place in the start queue while queued, else null",
            "minimum": 1,
            "type": [
              "integer",
              "null"
            ]
          },
          "scenario": {
            "type": "string"
          },
          "sim_time": {
            "type": "number"
          },
          "status": {
            "$ref": "#/components/schemas/Status"
          },
          "telemetry_rows": {
            "type": "integer"
          },
          "timings": {
            "properties": {
              "created_at": {
                "type": "number"
              },
              "finished_at": {
                "type": [
                  "number",
                  "null"
                ]
              },
              "started_at": {
                "type": [
                  "number",
                  "null"
                ]
              },
              "wall_s": {
                "type": [
                  "number",
                  "null"
                ]
              }
            },
            "type": "object"
          },
          "version": {
            "type": "string"
          }
        },
        "required": [
          "id",
          "status",
          "config",
          "progress",
          "timings",
          "metrics",
          "error",
          "events",
          "event_counts"
        ],
        "type": "object"
      },
      "RunConfig": {
        "additionalProperties": false,
        "description": "Every field is optional: the preset named by `scenario` fills the rest (the defaults shown are those of paper_nominal). Unknown fields are errors.",
        "properties": {
          "battery": {
            "additionalProperties": false,
            "description": "a battery pack of series cells supplying that power; off: an endless supply",
            "properties": {
              "allocator_knows_voltage": {
                "default": true,
                "description": "the allocator's thrust limit follows the measured voltage (a flight controller's battery compensation); false: it keeps plant.thrust_max and the rotors saturate unannounced",
                "type": "boolean"
              },
              "capacity": {
                "default": 5.0,
                "description": "charge of a full pack [Ah]",
                "exclusiveMinimum": 0.0,
                "maximum": 1000.0,
                "type": "number"
              },
              "cell_resistance": {
                "default": 0.005,
                "description": "internal resistance of one cell; the pack's is cells × this [ohm]",
                "maximum": 10.0,
                "minimum": 0.0,
                "type": "number"
              },
              "cells": {
                "default": 4,
                "description": "cells in series (4: a 4S pack)",
                "maximum": 24.0,
                "minimum": 1.0,
                "type": "integer"
              },
              "enabled": {
                "default": false,
                "description": "fly on the battery: its voltage sag lowers the rotors' thrust limit, its state of charge falls",
                "type": "boolean"
              },
              "initial_soc": {
                "default": 1.0,
                "description": "state of charge at t = 0",
                "exclusiveMinimum": 0.0,
                "maximum": 1.0,
                "type": "number"
              }
            },
            "type": "object"
          },
          "controller": {
            "additionalProperties": false,
            "description": "the controller and its gains",
            "properties": {
              "cold_start": {
                "default": false,
                "description": "θ_F = 0 and θ_g at its lower bound (§7)",
                "type": "boolean"
              },
              "command_filter": {
                "additionalProperties": false,
                "description": "second-order filter of φ_d, θ_d (§7)",
                "properties": {
                  "wn": {
                    "default": 20.0,
                    "description": "natural frequency [rad/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "zeta": {
                    "default": 0.9,
                    "description": "damping ratio",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "fou": {
                "default": "scaled",
                "description": "footprint of uncertainty of the IT2 MFs (§5)",
                "enum": [
                  "scaled",
                  "uncertain_sigma",
                  "uncertain_mean"
                ],
                "type": "string"
              },
              "fou_delta": {
                "default": 0.2,
                "description": "δ of the uncertain_* FOUs",
                "exclusiveMaximum": 1.0,
                "minimum": 0.0,
                "type": "number"
              },
              "phi": {
                "additionalProperties": false,
                "description": "adaptive subsystem gains (§7)",
                "properties": {
                  "beta": {
                    "default": 0.5,
                    "description": "width β of the T1 hitting FLC (8)-(13) [axis rate]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000.0,
                    "type": "number"
                  },
                  "c": {
                    "default": 16.0,
                    "description": "sliding surface slope, s = ė + c e (31) [1/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "eta": {
                    "default": 24.0,
                    "description": "hitting gain η of (31) [axis accel]",
                    "maximum": 1000000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gamma": {
                    "default": [
                      800.0,
                      800.0,
                      5.0,
                      5.0
                    ],
                    "description": "adaptation rates γ1..γ4 of (32)-(35)",
                    "items": {
                      "maximum": 1000000000.0,
                      "minimum": 0.0,
                      "type": "number"
                    },
                    "maxItems": 4,
                    "minItems": 4,
                    "type": "array"
                  },
                  "range": {
                    "default": [
                      0.6,
                      3.0
                    ],
                    "description": "MF centres span [-r, r] for the state and for the rate (§5) [state, rate]",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_f_bound": {
                    "default": 50.0,
                    "description": "projection bound M_F on |θ_F|",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": "number"
                  },
                  "theta_f_init": {
                    "default": 0.0,
                    "description": "initial consequents of F̂",
                    "maximum": 1000000000.0,
                    "minimum": -1000000000.0,
                    "type": "number"
                  },
                  "theta_g_bounds": {
                    "default": [
                      5.0,
                      100.0
                    ],
                    "description": "projection set [g_min, g_max] of θ_g",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_g_init": {
                    "default": null,
                    "description": "initial consequents of ĝ; null: from the prior (g for x, y; 1/m; 1/I)",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              },
              "pid": {
                "additionalProperties": false,
                "description": "cascaded PID baseline gains (§9)",
                "properties": {
                  "phi": {
                    "additionalProperties": false,
                    "properties": {
                      "i_limit": {
                        "default": 5.0,
                        "description": "bound on the integral term (anti-windup) [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kd": {
                        "default": 40.0,
                        "description": "derivative gain [1/s]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "ki": {
                        "default": 0.0,
                        "description": "integral gain [1/s^3]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kp": {
                        "default": 400.0,
                        "description": "proportional gain [1/s^2]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "psi": {
                    "additionalProperties": false,
                    "properties": {
                      "i_limit": {
                        "default": 2.0,
                        "description": "bound on the integral term (anti-windup) [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kd": {
                        "default": 12.0,
                        "description": "derivative gain [1/s]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "ki": {
                        "default": 2.0,
                        "description": "integral gain [1/s^3]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kp": {
                        "default": 36.0,
                        "description": "proportional gain [1/s^2]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "theta": {
                    "additionalProperties": false,
                    "properties": {
                      "i_limit": {
                        "default": 5.0,
                        "description": "bound on the integral term (anti-windup) [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kd": {
                        "default": 40.0,
                        "description": "derivative gain [1/s]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "ki": {
                        "default": 0.0,
                        "description": "integral gain [1/s^3]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kp": {
                        "default": 400.0,
                        "description": "proportional gain [1/s^2]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "x": {
                    "additionalProperties": false,
                    "properties": {
                      "i_limit": {
                        "default": 3.0,
                        "description": "bound on the integral term (anti-windup) [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kd": {
                        "default": 8.0,
                        "description": "derivative gain [1/s]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "ki": {
                        "default": 10.0,
                        "description": "integral gain [1/s^3]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kp": {
                        "default": 16.0,
                        "description": "proportional gain [1/s^2]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "y": {
                    "additionalProperties": false,
                    "properties": {
                      "i_limit": {
                        "default": 3.0,
                        "description": "bound on the integral term (anti-windup) [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kd": {
                        "default": 8.0,
                        "description": "derivative gain [1/s]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "ki": {
                        "default": 10.0,
                        "description": "integral gain [1/s^3]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kp": {
                        "default": 16.0,
                        "description": "proportional gain [1/s^2]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "z": {
                    "additionalProperties": false,
                    "properties": {
                      "i_limit": {
                        "default": 8.0,
                        "description": "bound on the integral term (anti-windup) [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kd": {
                        "default": 16.0,
                        "description": "derivative gain [1/s]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "ki": {
                        "default": 100.0,
                        "description": "integral gain [1/s^3]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "kp": {
                        "default": 64.0,
                        "description": "proportional gain [1/s^2]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  }
                },
                "type": "object"
              },
              "prior": {
                "additionalProperties": false,
                "description": "the controller's own nominal model (never the plant's true values)",
                "properties": {
                  "Ix": {
                    "default": 0.042,
                    "description": "nominal roll inertia [kg m^2]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000.0,
                    "type": "number"
                  },
                  "Iy": {
                    "default": 0.042,
                    "description": "nominal pitch inertia [kg m^2]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000.0,
                    "type": "number"
                  },
                  "Iz": {
                    "default": 0.075,
                    "description": "nominal yaw inertia [kg m^2]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000.0,
                    "type": "number"
                  },
                  "mass": {
                    "default": 1.6,
                    "description": "nominal mass [kg]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "psi": {
                "additionalProperties": false,
                "description": "adaptive subsystem gains (§7)",
                "properties": {
                  "beta": {
                    "default": 0.5,
                    "description": "width β of the T1 hitting FLC (8)-(13) [axis rate]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000.0,
                    "type": "number"
                  },
                  "c": {
                    "default": 8.0,
                    "description": "sliding surface slope, s = ė + c e (31) [1/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "eta": {
                    "default": 8.0,
                    "description": "hitting gain η of (31) [axis accel]",
                    "maximum": 1000000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gamma": {
                    "default": [
                      500.0,
                      500.0,
                      2.0,
                      2.0
                    ],
                    "description": "adaptation rates γ1..γ4 of (32)-(35)",
                    "items": {
                      "maximum": 1000000000.0,
                      "minimum": 0.0,
                      "type": "number"
                    },
                    "maxItems": 4,
                    "minItems": 4,
                    "type": "array"
                  },
                  "range": {
                    "default": [
                      3.2,
                      3.0
                    ],
                    "description": "MF centres span [-r, r] for the state and for the rate (§5) [state, rate]",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_f_bound": {
                    "default": 50.0,
                    "description": "projection bound M_F on |θ_F|",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": "number"
                  },
                  "theta_f_init": {
                    "default": 0.0,
                    "description": "initial consequents of F̂",
                    "maximum": 1000000000.0,
                    "minimum": -1000000000.0,
                    "type": "number"
                  },
                  "theta_g_bounds": {
                    "default": [
                      3.0,
                      60.0
                    ],
                    "description": "projection set [g_min, g_max] of θ_g",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_g_init": {
                    "default": null,
                    "description": "initial consequents of ĝ; null: from the prior (g for x, y; 1/m; 1/I)",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              },
              "smc": {
                "additionalProperties": false,
                "description": "sliding-mode baseline gains (§9)",
                "properties": {
                  "phi": {
                    "additionalProperties": false,
                    "properties": {
                      "beta": {
                        "default": 0.5,
                        "description": "boundary layer of sat(s/β) [axis rate]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 1000000.0,
                        "type": "number"
                      },
                      "c": {
                        "default": 16.0,
                        "description": "surface slope [1/s]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 10000.0,
                        "type": "number"
                      },
                      "k": {
                        "default": 30.0,
                        "description": "switching gain [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "psi": {
                    "additionalProperties": false,
                    "properties": {
                      "beta": {
                        "default": 0.5,
                        "description": "boundary layer of sat(s/β) [axis rate]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 1000000.0,
                        "type": "number"
                      },
                      "c": {
                        "default": 8.0,
                        "description": "surface slope [1/s]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 10000.0,
                        "type": "number"
                      },
                      "k": {
                        "default": 10.0,
                        "description": "switching gain [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "theta": {
                    "additionalProperties": false,
                    "properties": {
                      "beta": {
                        "default": 0.5,
                        "description": "boundary layer of sat(s/β) [axis rate]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 1000000.0,
                        "type": "number"
                      },
                      "c": {
                        "default": 16.0,
                        "description": "surface slope [1/s]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 10000.0,
                        "type": "number"
                      },
                      "k": {
                        "default": 30.0,
                        "description": "switching gain [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "x": {
                    "additionalProperties": false,
                    "properties": {
                      "beta": {
                        "default": 0.15,
                        "description": "boundary layer of sat(s/β) [axis rate]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 1000000.0,
                        "type": "number"
                      },
                      "c": {
                        "default": 5.0,
                        "description": "surface slope [1/s]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 10000.0,
                        "type": "number"
                      },
                      "k": {
                        "default": 2.5,
                        "description": "switching gain [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "y": {
                    "additionalProperties": false,
                    "properties": {
                      "beta": {
                        "default": 0.15,
                        "description": "boundary layer of sat(s/β) [axis rate]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 1000000.0,
                        "type": "number"
                      },
                      "c": {
                        "default": 5.0,
                        "description": "surface slope [1/s]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 10000.0,
                        "type": "number"
                      },
                      "k": {
                        "default": 2.5,
                        "description": "switching gain [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "z": {
                    "additionalProperties": false,
                    "properties": {
                      "beta": {
                        "default": 0.1,
                        "description": "boundary layer of sat(s/β) [axis rate]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 1000000.0,
                        "type": "number"
                      },
                      "c": {
                        "default": 6.0,
                        "description": "surface slope [1/s]",
                        "exclusiveMinimum": 0.0,
                        "maximum": 10000.0,
                        "type": "number"
                      },
                      "k": {
                        "default": 8.0,
                        "description": "switching gain [axis accel]",
                        "maximum": 1000000.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  }
                },
                "type": "object"
              },
              "stack": {
                "additionalProperties": false,
                "description": "the flight stack between the measured state and the law: filters, boundary layer (§11)",
                "properties": {
                  "boundary_scale": {
                    "default": [
                      1.0,
                      1.0,
                      1.0,
                      2.5,
                      2.5,
                      4.0
                    ],
                    "description": "boundary layer Φ = scale × β of each axis's hitting term; smc's sign(s) flies as sat(s/Φ) [x, y, z, φ, θ, ψ]",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000.0,
                      "type": "number"
                    },
                    "maxItems": 6,
                    "minItems": 6,
                    "type": "array"
                  },
                  "disturbance_cutoff": {
                    "default": 0.0,
                    "description": "low-pass of the disturbance observer: the measured acceleration less what the thrust and attitude explain, fed forward to the x, y and z laws; 0: off [Hz]",
                    "maximum": 10000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "disturbance_limit": {
                    "default": 4.9,
                    "description": "bound on each axis of the disturbance observer's estimate [m/s^2]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "dterm_cutoff": {
                    "default": 0.0,
                    "description": "second low-pass on the rates the law's derivative terms use (PX4 IMU_DGYRO_CUTOFF); 0: off [Hz]",
                    "maximum": 10000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "enabled": {
                    "default": false,
                    "description": "fly the stack; off: the law sees the measurement untouched (the paper's path)",
                    "type": "boolean"
                  },
                  "gyro_cutoff": {
                    "default": 12.0,
                    "description": "2nd-order Butterworth low-pass on the angular rates (PX4 IMU_GYRO_CUTOFF); 0: off [Hz]",
                    "maximum": 10000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gyro_notch_bandwidth": {
                    "default": 20.0,
                    "description": "the notch's -3 dB width (PX4 IMU_GYRO_NF0_BW) [Hz]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "gyro_notch_freq": {
                    "default": 0.0,
                    "description": "notch centre on the angular rates (PX4 IMU_GYRO_NF0_FRQ); 0: off [Hz]",
                    "maximum": 10000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "velocity_cutoff": {
                    "default": 10.0,
                    "description": "2nd-order Butterworth low-pass on the velocities; 0: off [Hz]",
                    "maximum": 10000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "yaw_cutoff": {
                    "default": 5.0,
                    "description": "a further low-pass on the yaw rate alone (Betaflight yaw_lowpass_hz); 0: off [Hz]",
                    "maximum": 10000.0,
                    "minimum": 0.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "switching": {
                "default": "sat",
                "description": "smc switching function: sat(s/β) or sign(s) (chatters)",
                "enum": [
                  "sat",
                  "sign"
                ],
                "type": "string"
              },
              "theta": {
                "additionalProperties": false,
                "description": "adaptive subsystem gains (§7)",
                "properties": {
                  "beta": {
                    "default": 0.5,
                    "description": "width β of the T1 hitting FLC (8)-(13) [axis rate]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000.0,
                    "type": "number"
                  },
                  "c": {
                    "default": 16.0,
                    "description": "sliding surface slope, s = ė + c e (31) [1/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "eta": {
                    "default": 24.0,
                    "description": "hitting gain η of (31) [axis accel]",
                    "maximum": 1000000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gamma": {
                    "default": [
                      800.0,
                      800.0,
                      5.0,
                      5.0
                    ],
                    "description": "adaptation rates γ1..γ4 of (32)-(35)",
                    "items": {
                      "maximum": 1000000000.0,
                      "minimum": 0.0,
                      "type": "number"
                    },
                    "maxItems": 4,
                    "minItems": 4,
                    "type": "array"
                  },
                  "range": {
                    "default": [
                      0.6,
                      3.0
                    ],
                    "description": "MF centres span [-r, r] for the state and for the rate (§5) [state, rate]",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_f_bound": {
                    "default": 50.0,
                    "description": "projection bound M_F on |θ_F|",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": "number"
                  },
                  "theta_f_init": {
                    "default": 0.0,
                    "description": "initial consequents of F̂",
                    "maximum": 1000000000.0,
                    "minimum": -1000000000.0,
                    "type": "number"
                  },
                  "theta_g_bounds": {
                    "default": [
                      5.0,
                      100.0
                    ],
                    "description": "projection set [g_min, g_max] of θ_g",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_g_init": {
                    "default": null,
                    "description": "initial consequents of ĝ; null: from the prior (g for x, y; 1/m; 1/I)",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              },
              "tilt_max": {
                "default": 0.5,
                "description": "tilt limit before the inversion (§7) [rad]",
                "exclusiveMinimum": 0.0,
                "maximum": 1.4,
                "type": "number"
              },
              "type": {
                "default": "it2_adaptive",
                "description": "which controller flies",
                "enum": [
                  "it2_adaptive",
                  "t1_adaptive",
                  "smc",
                  "pid"
                ],
                "type": "string"
              },
              "type_reduction": {
                "default": "fast",
                "description": "type reduction: the paper's Karnik-Mendel iteration or the faster exact method",
                "enum": [
                  "fast",
                  "km"
                ],
                "type": "string"
              },
              "x": {
                "additionalProperties": false,
                "description": "adaptive subsystem gains (§7)",
                "properties": {
                  "beta": {
                    "default": 0.5,
                    "description": "width β of the T1 hitting FLC (8)-(13) [axis rate]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000.0,
                    "type": "number"
                  },
                  "c": {
                    "default": 8.0,
                    "description": "sliding surface slope, s = ė + c e (31) [1/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "eta": {
                    "default": 1.5,
                    "description": "hitting gain η of (31) [axis accel]",
                    "maximum": 1000000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gamma": {
                    "default": [
                      100.0,
                      100.0,
                      0.2,
                      0.2
                    ],
                    "description": "adaptation rates γ1..γ4 of (32)-(35)",
                    "items": {
                      "maximum": 1000000000.0,
                      "minimum": 0.0,
                      "type": "number"
                    },
                    "maxItems": 4,
                    "minItems": 4,
                    "type": "array"
                  },
                  "range": {
                    "default": [
                      3.0,
                      2.0
                    ],
                    "description": "MF centres span [-r, r] for the state and for the rate (§5) [state, rate]",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_f_bound": {
                    "default": 10.0,
                    "description": "projection bound M_F on |θ_F|",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": "number"
                  },
                  "theta_f_init": {
                    "default": 0.0,
                    "description": "initial consequents of F̂",
                    "maximum": 1000000000.0,
                    "minimum": -1000000000.0,
                    "type": "number"
                  },
                  "theta_g_bounds": {
                    "default": [
                      2.0,
                      30.0
                    ],
                    "description": "projection set [g_min, g_max] of θ_g",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_g_init": {
                    "default": null,
                    "description": "initial consequents of ĝ; null: from the prior (g for x, y; 1/m; 1/I)",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              },
              "y": {
                "additionalProperties": false,
                "description": "adaptive subsystem gains (§7)",
                "properties": {
                  "beta": {
                    "default": 0.5,
                    "description": "width β of the T1 hitting FLC (8)-(13) [axis rate]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000.0,
                    "type": "number"
                  },
                  "c": {
                    "default": 8.0,
                    "description": "sliding surface slope, s = ė + c e (31) [1/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "eta": {
                    "default": 1.5,
                    "description": "hitting gain η of (31) [axis accel]",
                    "maximum": 1000000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gamma": {
                    "default": [
                      100.0,
                      100.0,
                      0.2,
                      0.2
                    ],
                    "description": "adaptation rates γ1..γ4 of (32)-(35)",
                    "items": {
                      "maximum": 1000000000.0,
                      "minimum": 0.0,
                      "type": "number"
                    },
                    "maxItems": 4,
                    "minItems": 4,
                    "type": "array"
                  },
                  "range": {
                    "default": [
                      3.0,
                      2.0
                    ],
                    "description": "MF centres span [-r, r] for the state and for the rate (§5) [state, rate]",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_f_bound": {
                    "default": 10.0,
                    "description": "projection bound M_F on |θ_F|",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": "number"
                  },
                  "theta_f_init": {
                    "default": 0.0,
                    "description": "initial consequents of F̂",
                    "maximum": 1000000000.0,
                    "minimum": -1000000000.0,
                    "type": "number"
                  },
                  "theta_g_bounds": {
                    "default": [
                      2.0,
                      30.0
                    ],
                    "description": "projection set [g_min, g_max] of θ_g",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_g_init": {
                    "default": null,
                    "description": "initial consequents of ĝ; null: from the prior (g for x, y; 1/m; 1/I)",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              },
              "z": {
                "additionalProperties": false,
                "description": "adaptive subsystem gains (§7)",
                "properties": {
                  "beta": {
                    "default": 0.5,
                    "description": "width β of the T1 hitting FLC (8)-(13) [axis rate]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000.0,
                    "type": "number"
                  },
                  "c": {
                    "default": 8.0,
                    "description": "sliding surface slope, s = ė + c e (31) [1/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "eta": {
                    "default": 16.0,
                    "description": "hitting gain η of (31) [axis accel]",
                    "maximum": 1000000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gamma": {
                    "default": [
                      5000.0,
                      5000.0,
                      0.01,
                      0.01
                    ],
                    "description": "adaptation rates γ1..γ4 of (32)-(35)",
                    "items": {
                      "maximum": 1000000000.0,
                      "minimum": 0.0,
                      "type": "number"
                    },
                    "maxItems": 4,
                    "minItems": 4,
                    "type": "array"
                  },
                  "range": {
                    "default": [
                      3.0,
                      2.0
                    ],
                    "description": "MF centres span [-r, r] for the state and for the rate (§5) [state, rate]",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_f_bound": {
                    "default": 30.0,
                    "description": "projection bound M_F on |θ_F|",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": "number"
                  },
                  "theta_f_init": {
                    "default": -9.81,
                    "description": "initial consequents of F̂",
                    "maximum": 1000000000.0,
                    "minimum": -1000000000.0,
                    "type": "number"
                  },
                  "theta_g_bounds": {
                    "default": [
                      0.2,
                      2.0
                    ],
                    "description": "projection set [g_min, g_max] of θ_g",
                    "items": {
                      "exclusiveMinimum": 0.0,
                      "maximum": 1000000000.0,
                      "type": "number"
                    },
                    "maxItems": 2,
                    "minItems": 2,
                    "type": "array"
                  },
                  "theta_g_init": {
                    "default": null,
                    "description": "initial consequents of ĝ; null: from the prior (g for x, y; 1/m; 1/I)",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000000000.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              }
            },
            "type": "object"
          },
          "disturbances": {
            "additionalProperties": false,
            "description": "wind, torque and gusts",
            "properties": {
              "dryden": {
                "additionalProperties": false,
                "description": "Dryden turbulence (MIL-F-8785C low altitude), for wind = dryden",
                "properties": {
                  "altitude": {
                    "default": 10.0,
                    "description": "altitude h of the scale lengths and intensities (the low-altitude model: 10 to 1000 ft) [m]",
                    "maximum": 304.8,
                    "minimum": 3.048,
                    "type": "number"
                  },
                  "direction": {
                    "default": 0.0,
                    "description": "heading the mean wind blows towards, from +x towards +y (u along it) [rad]",
                    "maximum": 6.283185307179586,
                    "minimum": -6.283185307179586,
                    "type": "number"
                  },
                  "drag": {
                    "default": 0.25,
                    "description": "translational drag c_d: the force is c_d × the air's velocity, W = F/m [kg/s]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "intensity": {
                    "default": "light",
                    "description": "MIL-F-8785C level: W20 = 15, 30 or 45 kn (7.72, 15.43, 23.15 m/s)",
                    "enum": [
                      "light",
                      "moderate",
                      "severe"
                    ],
                    "type": "string"
                  },
                  "mean_wind": {
                    "default": false,
                    "description": "also blow the mean wind U(h) = W20 ln(h/z0)/ln(20 ft/z0) along direction",
                    "type": "boolean"
                  },
                  "w20": {
                    "default": null,
                    "description": "wind speed at 20 ft; null: from intensity (a number overrides it) [m/s]",
                    "maximum": 50.0,
                    "minimum": 0.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              },
              "gusts": {
                "description": "windows of extra acceleration",
                "items": {
                  "additionalProperties": false,
                  "properties": {
                    "accel": {
                      "default": [
                        0.0,
                        0.0,
                        0.0
                      ],
                      "description": "acceleration added to ẍ, ÿ, z̈ [m/s^2]",
                      "items": {
                        "maximum": 100.0,
                        "minimum": -100.0,
                        "type": "number"
                      },
                      "maxItems": 3,
                      "minItems": 3,
                      "type": "array"
                    },
                    "duration": {
                      "default": 1.0,
                      "description": "length [s]",
                      "exclusiveMinimum": 0.0,
                      "maximum": 3600.0,
                      "type": "number"
                    },
                    "t": {
                      "default": 0.0,
                      "description": "start [s]",
                      "maximum": 3600.0,
                      "minimum": 0.0,
                      "type": "number"
                    }
                  },
                  "type": "object"
                },
                "maxItems": 64,
                "type": "array"
              },
              "torque": {
                "default": "none",
                "description": "torque disturbances d1..d3: none or torque_ratio × wind_scale × (88)",
                "enum": [
                  "none",
                  "paper"
                ],
                "type": "string"
              },
              "torque_ratio": {
                "default": 0.1,
                "description": "d_i = ratio × W_i",
                "maximum": 100.0,
                "minimum": -100.0,
                "type": "number"
              },
              "wind": {
                "default": "none",
                "description": "wind W1..W3: none, the paper's (88), constant, or Dryden turbulence through drag",
                "enum": [
                  "none",
                  "paper",
                  "constant",
                  "dryden"
                ],
                "type": "string"
              },
              "wind_accel": {
                "default": [
                  0.0,
                  0.0,
                  0.0
                ],
                "description": "constant wind vector [m/s^2]",
                "items": {
                  "maximum": 100.0,
                  "minimum": -100.0,
                  "type": "number"
                },
                "maxItems": 3,
                "minItems": 3,
                "type": "array"
              },
              "wind_as": {
                "default": "acceleration",
                "description": "W of paper and constant enters as an acceleration (47) or as a force (W/m); dryden is a force",
                "enum": [
                  "acceleration",
                  "force"
                ],
                "type": "string"
              },
              "wind_scale": {
                "default": 1.0,
                "description": "multiplies W of every wind model (and the paper torque, which follows (88)) [×]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "wind_start": {
                "default": 0.0,
                "description": "constant wind starts [s]",
                "maximum": 3600.0,
                "minimum": 0.0,
                "type": "number"
              }
            },
            "type": "object"
          },
          "dt_control": {
            "default": 0.001,
            "description": "control period, a multiple of dt_plant [s]",
            "maximum": 0.1,
            "minimum": 1e-05,
            "type": "number"
          },
          "dt_plant": {
            "default": 0.001,
            "description": "RK4 step [s]",
            "maximum": 0.01,
            "minimum": 1e-05,
            "type": "number"
          },
          "duration": {
            "default": 120.0,
            "description": "simulated time [s]",
            "exclusiveMinimum": 0.0,
            "maximum": 3600.0,
            "type": "number"
          },
          "estimator": {
            "additionalProperties": false,
            "description": "the state estimator the controller flies on",
            "properties": {
              "output": {
                "additionalProperties": false,
                "description": "the output predictor: lets the EKF's corrections through to the controller as first-order responses instead of steps (PX4 EKF2_TAU_POS / EKF2_TAU_VEL); 0: as steps",
                "properties": {
                  "attitude": {
                    "default": 0.0,
                    "description": "time constant of the attitude corrections [s]",
                    "maximum": 10.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "position": {
                    "default": 0.0,
                    "description": "time constant of the position corrections [s]",
                    "maximum": 10.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "velocity": {
                    "default": 0.0,
                    "description": "time constant of the velocity corrections [s]",
                    "maximum": 10.0,
                    "minimum": 0.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "type": {
                "default": "none",
                "description": "none: the sensors' state as it is (ideal sensors); ekf: an error-state EKF on the imu_gnss or imu_mocap sensors",
                "enum": [
                  "none",
                  "ekf"
                ],
                "type": "string"
              }
            },
            "type": "object"
          },
          "faults": {
            "description": "rotor effectiveness losses",
            "items": {
              "additionalProperties": false,
              "properties": {
                "effectiveness": {
                  "default": 0.0,
                  "description": "λ: 0 lost, 1 healthy",
                  "maximum": 1.0,
                  "minimum": 0.0,
                  "type": "number"
                },
                "known_to_allocator": {
                  "default": true,
                  "description": "the allocator excludes the rotor",
                  "type": "boolean"
                },
                "rotor": {
                  "default": 3,
                  "description": "rotor 1..8",
                  "maximum": 8.0,
                  "minimum": 1.0,
                  "type": "integer"
                },
                "t": {
                  "default": 30.0,
                  "description": "from this time [s]",
                  "maximum": 3600.0,
                  "minimum": 0.0,
                  "type": "number"
                }
              },
              "type": "object"
            },
            "maxItems": 64,
            "type": "array"
          },
          "fdi": {
            "additionalProperties": false,
            "description": "fault detection and isolation: the allocator learns of a lost rotor by itself",
            "properties": {
              "bandwidth": {
                "default": 50.0,
                "description": "of each of the residual's two first-order filters; bandwidth × dt_control < 1 [rad/s]",
                "exclusiveMinimum": 0.0,
                "maximum": 10000.0,
                "type": "number"
              },
              "enabled": {
                "default": false,
                "description": "detect and isolate rotor losses (needs estimator ekf)",
                "type": "boolean"
              },
              "inertia_time": {
                "default": 0.3,
                "description": "memory of the estimate of how much of the predicted angular acceleration is missing (an inertia the prior does not know) [s]",
                "exclusiveMinimum": 0.0,
                "maximum": 10000.0,
                "type": "number"
              },
              "min_explained": {
                "default": 0.8,
                "description": "share of |e|² the isolated rotor's signature must explain",
                "exclusiveMinimum": 0.0,
                "maximum": 1.0,
                "type": "number"
              },
              "motor_tau_prior": {
                "default": 0.0,
                "description": "the motors' time constant the detector assumes: the commanded thrusts pass through this first-order lag before predicting (0: no lag; a prior, not plant.motor_tau) [s]",
                "maximum": 10.0,
                "minimum": 0.0,
                "type": "number"
              },
              "persistence": {
                "default": 0.02,
                "description": "|e| above the threshold this long before isolating [s]",
                "maximum": 10.0,
                "minimum": 0.0,
                "type": "number"
              },
              "refine_after": {
                "default": 0.15,
                "description": "from an isolation to the refinement of its λ̂ (0: never) [s]",
                "maximum": 10.0,
                "minimum": 0.0,
                "type": "number"
              },
              "threshold": {
                "default": 1.5,
                "description": "detection threshold on the unexplained angular acceleration |e| [rad/s^2]",
                "exclusiveMinimum": 0.0,
                "maximum": 10000.0,
                "type": "number"
              }
            },
            "type": "object"
          },
          "initial_state": {
            "additionalProperties": false,
            "description": "where the vehicle starts (on the ground at rest by default)",
            "properties": {
              "dphi": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "dpsi": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "dtheta": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "dx": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "dy": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "dz": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "phi": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "psi": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "theta": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "x": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "y": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": -1000.0,
                "type": "number"
              },
              "z": {
                "default": 0.0,
                "description": "initial value [SI]",
                "maximum": 1000.0,
                "minimum": 0.0,
                "type": "number"
              }
            },
            "type": "object"
          },
          "name": {
            "default": "",
            "description": "a label for people",
            "maxLength": 200,
            "type": "string"
          },
          "pace": {
            "default": 0.0,
            "description": "a served run's speed (0: as fast as possible); the CLI and sweeps always fly as fast as possible [× real time]",
            "maximum": 1000.0,
            "minimum": 0.0,
            "type": "number"
          },
          "plant": {
            "additionalProperties": false,
            "description": "the true plant (§3, Table 2)",
            "properties": {
              "Ix": {
                "default": 0.042,
                "description": "roll inertia [kg m^2]",
                "exclusiveMinimum": 0.0,
                "maximum": 1000.0,
                "type": "number"
              },
              "Iy": {
                "default": 0.042,
                "description": "pitch inertia [kg m^2]",
                "exclusiveMinimum": 0.0,
                "maximum": 1000.0,
                "type": "number"
              },
              "Iz": {
                "default": 0.075,
                "description": "yaw inertia [kg m^2]",
                "exclusiveMinimum": 0.0,
                "maximum": 1000.0,
                "type": "number"
              },
              "K1": {
                "default": 0.0005567,
                "description": "translational drag, x [N/(m/s)]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "K2": {
                "default": 0.0005567,
                "description": "translational drag, y [N/(m/s)]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "K3": {
                "default": 0.0006354,
                "description": "translational drag, z [N/(m/s)]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "K4": {
                "default": 0.0005567,
                "description": "rotational drag, roll [N/(rad/s)]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "K5": {
                "default": 0.0005567,
                "description": "rotational drag, pitch [N/(rad/s)]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "K6": {
                "default": 0.0006354,
                "description": "rotational drag, yaw [N/(rad/s)]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "aero": {
                "additionalProperties": false,
                "description": "the air: coaxial interference, rotor drag, ground effect (each off by default)",
                "properties": {
                  "air_density": {
                    "default": 1.225,
                    "description": "air density ρ (ISA sea level) [kg/m^3]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10.0,
                    "type": "number"
                  },
                  "coaxial": {
                    "additionalProperties": false,
                    "description": "each lower rotor in its upper rotor's wake (momentum theory)",
                    "properties": {
                      "allocator_prior": {
                        "default": false,
                        "description": "the allocator knows each rotor's thrust factor at equal commands (a prior), and the fault detector the pairs' interference it comes from",
                        "type": "boolean"
                      },
                      "enabled": {
                        "default": false,
                        "description": "the pair's thrusts from the interference model",
                        "type": "boolean"
                      },
                      "spacing": {
                        "default": 0.08,
                        "description": "axial distance h between the disks of a pair; the lower disk is h below the upper [m]",
                        "maximum": 10.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "drag": {
                    "additionalProperties": false,
                    "description": "rotor drag and induced drag, ∝ rotor speed × the hub's airspeed (RotorPy)",
                    "properties": {
                      "enabled": {
                        "default": false,
                        "description": "add the rotors' drag force and moment",
                        "type": "boolean"
                      },
                      "induced_drag": {
                        "default": 0.000232,
                        "description": "k_z, along the rotor axis [N/((rad/s)(m/s))]",
                        "maximum": 1.0,
                        "minimum": 0.0,
                        "type": "number"
                      },
                      "rotor_drag": {
                        "default": 0.000119,
                        "description": "k_d, in the disk plane [N/((rad/s)(m/s))]",
                        "maximum": 1.0,
                        "minimum": 0.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "ground_effect": {
                    "additionalProperties": false,
                    "description": "each rotor's thrust near the ground (Cheeseman-Bennett)",
                    "properties": {
                      "enabled": {
                        "default": false,
                        "description": "T/T_free = 1/(1 - (R/4z)^2) at each rotor's height z",
                        "type": "boolean"
                      },
                      "min_height_ratio": {
                        "default": 0.5,
                        "description": "z/R below which the factor is held (the formula is singular at z = R/4)",
                        "exclusiveMinimum": 0.25,
                        "maximum": 10.0,
                        "type": "number"
                      }
                    },
                    "type": "object"
                  },
                  "rotor_height": {
                    "default": 0.2,
                    "description": "height of the upper rotors' disks above the vehicle's origin (the point resting on the ground) [m]",
                    "maximum": 10.0,
                    "minimum": -10.0,
                    "type": "number"
                  },
                  "rotor_radius": {
                    "default": 0.127,
                    "description": "rotor radius R (10-inch propellers) [m]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "arm": {
                "default": 0.23,
                "description": "arm length l [m]",
                "exclusiveMinimum": 0.0,
                "maximum": 10.0,
                "type": "number"
              },
              "drag": {
                "default": 3.232e-07,
                "description": "drag-torque coefficient K_d (d) [N m s^2]",
                "exclusiveMinimum": 0.0,
                "maximum": 1.0,
                "type": "number"
              },
              "esc_rate_hz": {
                "default": 0.0,
                "description": "ESC update rate: the command reaches the rotors at its ticks and is held between them (0: every plant step) [Hz]",
                "maximum": 100000.0,
                "minimum": 0.0,
                "type": "number"
              },
              "g": {
                "default": 9.81,
                "description": "gravity [m/s^2]",
                "maximum": 100.0,
                "minimum": 0.0,
                "type": "number"
              },
              "gyroscopic": {
                "default": "paper",
                "description": "signs of a6, a9 as printed, or derived from ω × H (§3)",
                "enum": [
                  "paper",
                  "physical"
                ],
                "type": "string"
              },
              "lift": {
                "default": 2.9842e-05,
                "description": "lift coefficient K_p (b) [N s^2]",
                "exclusiveMinimum": 0.0,
                "maximum": 1.0,
                "type": "number"
              },
              "mass": {
                "default": 1.6,
                "description": "vehicle mass m [kg]",
                "exclusiveMinimum": 0.0,
                "maximum": 1000.0,
                "type": "number"
              },
              "motor_tau": {
                "default": 0.0,
                "description": "first-order motor lag (0: ideal) [s]",
                "maximum": 1.0,
                "minimum": 0.0,
                "type": "number"
              },
              "omega_max": {
                "default": 0.0,
                "description": "rotor_model speed: top speed, the most commanded (0: none) [rad/s]",
                "maximum": 100000.0,
                "minimum": 0.0,
                "type": "number"
              },
              "omega_min": {
                "default": 0.0,
                "description": "rotor_model speed: idle speed, the least speed commanded [rad/s]",
                "maximum": 100000.0,
                "minimum": 0.0,
                "type": "number"
              },
              "omega_rate_max": {
                "default": 0.0,
                "description": "rotor_model speed: limit on |dΩ/dt| (0: none; needs rotor_tau > 0) [rad/s^2]",
                "maximum": 10000000.0,
                "minimum": 0.0,
                "type": "number"
              },
              "rotational_drag": {
                "default": "paper",
                "description": "a5 φ̇² as printed, or φ̇|φ̇| opposing motion (§3)",
                "enum": [
                  "paper",
                  "signed"
                ],
                "type": "string"
              },
              "rotor_inertia": {
                "default": 2.8385e-05,
                "description": "rotor inertia J_H [kg m^2]",
                "maximum": 1.0,
                "minimum": 0.0,
                "type": "number"
              },
              "rotor_model": {
                "default": "thrust",
                "description": "a rotor's state: its thrust (lagged by motor_tau), or its speed Ω with F = b Ω² (§3)",
                "enum": [
                  "thrust",
                  "speed"
                ],
                "type": "string"
              },
              "rotor_tau": {
                "default": 0.0,
                "description": "rotor_model speed: first-order lag of Ω (0: the speed follows the command at once) [s]",
                "maximum": 1.0,
                "minimum": 0.0,
                "type": "number"
              },
              "thrust_max": {
                "default": 6.0,
                "description": "per-rotor thrust limit [N]",
                "exclusiveMinimum": 0.0,
                "maximum": 1000.0,
                "type": "number"
              }
            },
            "type": "object"
          },
          "power": {
            "additionalProperties": false,
            "description": "what the rotors' thrust costs in power (docs/model.md \"Power and the battery\")",
            "properties": {
              "drive_efficiency": {
                "default": 0.8,
                "description": "η of motor and ESC together: the battery supplies P / η",
                "exclusiveMinimum": 0.0,
                "maximum": 1.0,
                "type": "number"
              },
              "figure_of_merit": {
                "default": 0.6,
                "description": "FM: ideal induced power over the rotor's shaft power, P = κ T^1.5 / (FM √(2ρA))",
                "exclusiveMinimum": 0.0,
                "maximum": 1.0,
                "type": "number"
              },
              "split": {
                "default": "allocator",
                "description": "allocator: the thrusts as the allocator gives them; min_power: moved within its null space (the upper/lower split of each coaxial pair) to the least power, same u3..u6",
                "enum": [
                  "allocator",
                  "min_power"
                ],
                "type": "string"
              }
            },
            "type": "object"
          },
          "record_every": {
            "default": 10,
            "description": "keep one telemetry row every N control steps",
            "maximum": 1000000.0,
            "minimum": 1.0,
            "type": "integer"
          },
          "reference": {
            "anyOf": [
              {
                "additionalProperties": false,
                "properties": {
                  "steps": {
                    "description": "quintic blends of one channel to a new value",
                    "items": {
                      "additionalProperties": false,
                      "properties": {
                        "axis": {
                          "default": "z",
                          "description": "channel",
                          "enum": [
                            "x",
                            "y",
                            "z",
                            "psi"
                          ],
                          "type": "string"
                        },
                        "duration": {
                          "default": 8.0,
                          "description": "length of the blend [s]",
                          "exclusiveMinimum": 0.0,
                          "maximum": 3600.0,
                          "type": "number"
                        },
                        "t": {
                          "default": 0.0,
                          "description": "start of the blend [s]",
                          "maximum": 3600.0,
                          "minimum": 0.0,
                          "type": "number"
                        },
                        "to": {
                          "default": 0.0,
                          "description": "value reached [m or rad]",
                          "maximum": 1000.0,
                          "minimum": -1000.0,
                          "type": "number"
                        }
                      },
                      "type": "object"
                    },
                    "maxItems": 64,
                    "type": "array"
                  },
                  "type": {
                    "description": "shape of the reference trajectory",
                    "enum": [
                      "steps"
                    ],
                    "type": "string"
                  }
                },
                "type": "object"
              },
              {
                "additionalProperties": false,
                "properties": {
                  "climb": {
                    "default": 4.0,
                    "description": "length of the climb blend [s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 3600.0,
                    "type": "number"
                  },
                  "t_start": {
                    "default": 0.0,
                    "description": "when the climb starts [s]",
                    "maximum": 3600.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "target": {
                    "default": [
                      0.0,
                      0.0,
                      1.5,
                      0.0
                    ],
                    "description": "x, y, z, ψ to hold [m, m, m, rad]",
                    "items": {
                      "maximum": 1000.0,
                      "minimum": -1000.0,
                      "type": "number"
                    },
                    "maxItems": 4,
                    "minItems": 4,
                    "type": "array"
                  },
                  "type": {
                    "description": "shape of the reference trajectory",
                    "enum": [
                      "hover"
                    ],
                    "type": "string"
                  }
                },
                "type": "object"
              },
              {
                "additionalProperties": false,
                "properties": {
                  "altitude": {
                    "default": 1.5,
                    "description": "height of the path [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "climb_rate": {
                    "default": 0.05,
                    "description": "vertical speed [m/s]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "omega": {
                    "default": 0.5,
                    "description": "angular rate along the path [rad/s]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "radius": {
                    "default": 1.0,
                    "description": "helix radius / figure-8 x amplitude [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "ramp": {
                    "default": 4.0,
                    "description": "fade-in of the path [s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 3600.0,
                    "type": "number"
                  },
                  "type": {
                    "description": "shape of the reference trajectory",
                    "enum": [
                      "helix"
                    ],
                    "type": "string"
                  }
                },
                "type": "object"
              },
              {
                "additionalProperties": false,
                "properties": {
                  "altitude": {
                    "default": 1.5,
                    "description": "height of the path [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "omega": {
                    "default": 0.5,
                    "description": "angular rate along the path [rad/s]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "radius": {
                    "default": 1.0,
                    "description": "helix radius / figure-8 x amplitude [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "ramp": {
                    "default": 4.0,
                    "description": "fade-in of the path [s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 3600.0,
                    "type": "number"
                  },
                  "type": {
                    "description": "shape of the reference trajectory",
                    "enum": [
                      "figure8"
                    ],
                    "type": "string"
                  },
                  "width": {
                    "default": 0.5,
                    "description": "figure-8 y amplitude [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              {
                "additionalProperties": false,
                "properties": {
                  "type": {
                    "description": "shape of the reference trajectory",
                    "enum": [
                      "waypoints"
                    ],
                    "type": "string"
                  },
                  "waypoints": {
                    "description": "rest-to-rest quintic segments",
                    "items": {
                      "additionalProperties": false,
                      "properties": {
                        "psi": {
                          "default": 0.0,
                          "description": "[rad]",
                          "maximum": 1000.0,
                          "minimum": -1000.0,
                          "type": "number"
                        },
                        "t": {
                          "default": 0.0,
                          "description": "arrival time [s]",
                          "exclusiveMinimum": 0.0,
                          "maximum": 3600.0,
                          "type": "number"
                        },
                        "x": {
                          "default": 0.0,
                          "description": "[m]",
                          "maximum": 1000.0,
                          "minimum": -1000.0,
                          "type": "number"
                        },
                        "y": {
                          "default": 0.0,
                          "description": "[m]",
                          "maximum": 1000.0,
                          "minimum": -1000.0,
                          "type": "number"
                        },
                        "z": {
                          "default": 0.0,
                          "description": "[m]",
                          "maximum": 1000.0,
                          "minimum": -1000.0,
                          "type": "number"
                        }
                      },
                      "type": "object"
                    },
                    "maxItems": 64,
                    "type": "array"
                  }
                },
                "type": "object"
              }
            ],
            "description": "the trajectory to track"
          },
          "scenario": {
            "default": "paper_nominal",
            "description": "the preset that fills every field not given",
            "enum": [
              "hover",
              "paper_nominal",
              "paper",
              "helix",
              "figure8",
              "rotor_failure",
              "sensor_fusion",
              "realistic_hover",
              "realistic_paper"
            ],
            "type": "string"
          },
          "seed": {
            "default": 1,
            "description": "seed of every random element",
            "maximum": 9.007199254740991e+15,
            "minimum": 0.0,
            "type": "integer"
          },
          "sensors": {
            "additionalProperties": false,
            "description": "what the controller measures",
            "properties": {
              "baro": {
                "additionalProperties": false,
                "description": "barometric height (Bosch BMP388)",
                "properties": {
                  "drift": {
                    "default": 0.005,
                    "description": "random walk of the offset [m/sqrt(s)]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "enabled": {
                    "default": true,
                    "description": "fly with a barometer",
                    "type": "boolean"
                  },
                  "noise_std": {
                    "default": 0.05,
                    "description": "white noise [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "rate": {
                    "default": 50.0,
                    "description": "1/rate a multiple of dt_control [Hz]",
                    "maximum": 1000.0,
                    "minimum": 0.01,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "bias": {
                "additionalProperties": false,
                "description": "bias per state",
                "properties": {
                  "dphi": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "dpsi": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "dtheta": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "dx": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "dy": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "dz": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "phi": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "psi": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "theta": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "x": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "y": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  },
                  "z": {
                    "default": 0.0,
                    "description": "bias [SI]",
                    "maximum": 100.0,
                    "minimum": -100.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "delay": {
                "default": 0.0,
                "description": "measurement delay [s]",
                "maximum": 1.0,
                "minimum": 0.0,
                "type": "number"
              },
              "gnss": {
                "additionalProperties": false,
                "description": "GNSS position and velocity, for imu_gnss (u-blox ZED-F9P)",
                "properties": {
                  "horizontal_std": {
                    "default": null,
                    "description": "σ of x and y; null: the grade's (RTK 0.0085, standard 1.27) [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  },
                  "latency": {
                    "default": 0.05,
                    "description": "age of a fix when it arrives [s]",
                    "maximum": 1.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "rate": {
                    "default": 10.0,
                    "description": "fix rate; 1/rate a multiple of dt_control [Hz]",
                    "maximum": 1000.0,
                    "minimum": 0.01,
                    "type": "number"
                  },
                  "velocity_std": {
                    "default": null,
                    "description": "σ per axis; null: 0.05 [m/s]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  },
                  "vertical_std": {
                    "default": null,
                    "description": "σ of z; null: the grade's (RTK 0.0148, standard 2.5) [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": [
                      "number",
                      "null"
                    ]
                  }
                },
                "type": "object"
              },
              "gnss_grade": {
                "default": "rtk",
                "description": "the GNSS noise figures: RTK (centimetre, u-blox ZED-F9P) or standard (metre)",
                "enum": [
                  "rtk",
                  "standard"
                ],
                "type": "string"
              },
              "imu": {
                "additionalProperties": false,
                "description": "gyroscope and accelerometer, every control step (Bosch BMI088)",
                "properties": {
                  "accel_bias_walk": {
                    "default": 0.0001,
                    "description": "accelerometer bias random walk [m/s^2/sqrt(s)]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "accel_noise_density": {
                    "default": 0.001716,
                    "description": "accelerometer white noise [m/s^2/sqrt(Hz)]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "accel_range": {
                    "default": 235.4,
                    "description": "accelerometer saturation [m/s^2]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 10000.0,
                    "type": "number"
                  },
                  "accel_turn_on_bias": {
                    "default": 0.0196,
                    "description": "σ of the accelerometer bias at turn-on [m/s^2]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gyro_bias_walk": {
                    "default": 1e-06,
                    "description": "gyro bias random walk [rad/s/sqrt(s)]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gyro_noise_density": {
                    "default": 0.0002443,
                    "description": "gyro white noise [rad/s/sqrt(Hz)]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "gyro_range": {
                    "default": 34.91,
                    "description": "gyro saturation [rad/s]",
                    "exclusiveMinimum": 0.0,
                    "maximum": 1000.0,
                    "type": "number"
                  },
                  "gyro_turn_on_bias": {
                    "default": 0.001745,
                    "description": "σ of the gyro bias at turn-on [rad/s]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "mag": {
                "additionalProperties": false,
                "description": "magnetic heading (Bosch BMM150)",
                "properties": {
                  "enabled": {
                    "default": true,
                    "description": "fly with a magnetometer (the ekf needs it)",
                    "type": "boolean"
                  },
                  "heading_std": {
                    "default": 0.015,
                    "description": "σ of the heading [rad]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "rate": {
                    "default": 50.0,
                    "description": "1/rate a multiple of dt_control [Hz]",
                    "maximum": 1000.0,
                    "minimum": 0.01,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "mocap": {
                "additionalProperties": false,
                "description": "motion-capture position, for imu_mocap (OptiTrack / Vicon)",
                "properties": {
                  "latency": {
                    "default": 0.005,
                    "description": "age of a frame when it arrives [s]",
                    "maximum": 1.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "position_std": {
                    "default": 0.0002,
                    "description": "σ per axis [m]",
                    "maximum": 1000.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "rate": {
                    "default": 100.0,
                    "description": "frame rate; 1/rate a multiple of dt_control [Hz]",
                    "maximum": 1000.0,
                    "minimum": 0.01,
                    "type": "number"
                  }
                },
                "type": "object"
              },
              "model": {
                "default": "ideal",
                "description": "ideal: the state with noise_std, bias, delay; imu_gnss / imu_mocap: an IMU at the control rate, GNSS or motion-capture position, barometer and magnetometer (needs estimator ekf)",
                "enum": [
                  "ideal",
                  "imu_gnss",
                  "imu_mocap"
                ],
                "type": "string"
              },
              "noise_std": {
                "additionalProperties": false,
                "description": "Gaussian noise per state",
                "properties": {
                  "dphi": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "dpsi": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "dtheta": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "dx": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "dy": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "dz": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "phi": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "psi": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "theta": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "x": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "y": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  },
                  "z": {
                    "default": 0.0,
                    "description": "std [SI]",
                    "maximum": 100.0,
                    "minimum": 0.0,
                    "type": "number"
                  }
                },
                "type": "object"
              }
            },
            "type": "object"
          },
          "stream_hz": {
            "default": 30.0,
            "description": "WebSocket frame rate [Hz]",
            "exclusiveMinimum": 0.0,
            "maximum": 240.0,
            "type": "number"
          },
          "variations": {
            "description": "plant changes the controller is not told of",
            "items": {
              "additionalProperties": false,
              "properties": {
                "inertia_scale": {
                  "default": 1.0,
                  "description": "inertias × nominal [×]",
                  "exclusiveMinimum": 0.0,
                  "maximum": 100.0,
                  "type": "number"
                },
                "mass_scale": {
                  "default": 1.0,
                  "description": "mass × nominal [×]",
                  "exclusiveMinimum": 0.0,
                  "maximum": 100.0,
                  "type": "number"
                },
                "t": {
                  "default": 60.0,
                  "description": "from this time [s]",
                  "maximum": 3600.0,
                  "minimum": 0.0,
                  "type": "number"
                }
              },
              "type": "object"
            },
            "maxItems": 64,
            "type": "array"
          }
        },
        "title": "octosim run config",
        "type": "object"
      },
      "RunCreated": {
        "properties": {
          "config": {
            "$ref": "#/components/schemas/RunConfig"
          },
          "id": {
            "$ref": "#/components/schemas/RunId"
          },
          "links": {
            "$ref": "#/components/schemas/Links"
          },
          "owner": {
            "$ref": "#/components/schemas/Owner"
          },
          "status": {
            "const": "queued"
          }
        },
        "required": [
          "id",
          "status",
          "config",
          "links",
          "owner"
        ],
        "type": "object"
      },
      "RunId": {
        "description": "16 characters of lowercase Crockford base32, time-sortable",
        "pattern": "^[0-9a-hjkmnp-tv-z]{16}$",
        "type": "string"
      },
      "RunList": {
        "properties": {
          "next_cursor": {
            "type": [
              "string",
              "null"
            ]
          },
          "runs": {
            "items": {
              "$ref": "#/components/schemas/RunSummary"
            },
            "type": "array"
          }
        },
        "required": [
          "runs",
          "next_cursor"
        ],
        "type": "object"
      },
      "RunSummary": {
        "properties": {
          "controller": {
            "type": "string"
          },
          "created_at": {
            "type": "number"
          },
          "error": {
            "type": [
              "string",
              "null"
            ]
          },
          "event_counts": {
            "$ref": "#/components/schemas/EventCounts"
          },
          "finished_at": {
            "type": [
              "number",
              "null"
            ]
          },
          "id": {
            "$ref": "#/components/schemas/RunId"
          },
          "metrics": {
            "description": "headline metrics",
            "type": [
              "object",
              "null"
            ]
          },
          "name": {
            "type": "string"
          },
          "owner": {
            "$ref": "#/components/schemas/Owner"
          },
          "paused": {
            "type": "boolean"
          },
          "progress": {
            "maximum": 1,
            "minimum": 0,
            "type": "number"
          },
          "scenario": {
            "type": "string"
          },
          "sim_time": {
            "type": "number"
          },
          "started_at": {
            "type": [
              "number",
              "null"
            ]
          },
          "status": {
            "$ref": "#/components/schemas/Status"
          }
        },
        "required": [
          "id",
          "status",
          "progress"
        ],
        "type": "object"
      },
      "Scenarios": {
        "properties": {
          "scenarios": {
            "items": {
              "properties": {
                "config": {
                  "$ref": "#/components/schemas/RunConfig"
                },
                "description": {
                  "type": "string"
                },
                "name": {
                  "type": "string"
                }
              },
              "required": [
                "name",
                "description",
                "config"
              ],
              "type": "object"
            },
            "type": "array"
          }
        },
        "required": [
          "scenarios"
        ],
        "type": "object"
      },
      "ServerMessage": {
        "description": "WebSocket messages from the server, one JSON text message each.",
        "oneOf": [
          {
            "properties": {
              "columns": {
                "items": {
                  "type": "string"
                },
                "type": "array"
              },
              "history": {
                "items": {
                  "type": "array"
                },
                "maxItems": 4000,
                "type": "array"
              },
              "run": {
                "description": "the run config with id, status and queue_position (1-based place in the start queue, null when not queued)",
                "type": "object"
              },
              "type": {
                "const": "hello"
              }
            },
            "required": [
              "type",
              "run",
              "columns",
              "history"
            ],
            "type": "object"
          },
          {
            "properties": {
              "queue_position": {
                "description": "while the run waits to start: its 1-based place in the queue (a frame without rows each time it changes); absent once it runs",
                "minimum": 1,
                "type": "integer"
              },
              "rows": {
                "items": {
                  "type": "array"
                },
                "type": "array"
              },
              "type": {
                "const": "frame"
              }
            },
            "required": [
              "type",
              "rows"
            ],
            "type": "object"
          },
          {
            "properties": {
              "kind": {
                "type": "string"
              },
              "t": {
                "type": "number"
              },
              "type": {
                "const": "event"
              }
            },
            "required": [
              "type",
              "t",
              "kind"
            ],
            "type": "object"
          },
          {
            "$ref": "#/components/schemas/Ack"
          },
          {
            "$ref": "#/components/schemas/CommandError"
          },
          {
            "allOf": [
              {
                "$ref": "#/components/schemas/Internals"
              },
              {
                "required": [
                  "type"
                ]
              }
            ]
          },
          {
            "properties": {
              "metrics": {
                "oneOf": [
                  {
                    "$ref": "#/components/schemas/Metrics"
                  },
                  {
                    "type": "null"
                  }
                ]
              },
              "reason": {
                "type": "string"
              },
              "status": {
                "$ref": "#/components/schemas/Status"
              },
              "type": {
                "const": "end"
              }
            },
            "required": [
              "type",
              "status"
            ],
            "type": "object"
          }
        ]
      },
      "Session": {
        "additionalProperties": false,
        "properties": {
          "identity": {
            "description": "who the request comes from: a student (their octosim_student cookie, students mode only), the teacher (Authorization: Bearer <token>), or null",
            "oneOf": [
              {
                "additionalProperties": false,
                "properties": {
                  "id": {
                    "$ref": "#/components/schemas/StudentId"
                  },
                  "kind": {
                    "const": "student"
                  },
                  "name": {
                    "type": "string"
                  }
                },
                "required": [
                  "kind",
                  "id",
                  "name"
                ],
                "type": "object"
              },
              {
                "additionalProperties": false,
                "properties": {
                  "kind": {
                    "const": "teacher"
                  }
                },
                "required": [
                  "kind"
                ],
                "type": "object"
              },
              {
                "type": "null"
              }
            ]
          },
          "limits": {
            "additionalProperties": false,
            "description": "students mode only: each student's limits (0: none)",
            "properties": {
              "live_runs": {
                "minimum": 0,
                "type": "integer"
              },
              "runs_per_minute": {
                "minimum": 0,
                "type": "integer"
              }
            },
            "required": [
              "live_runs",
              "runs_per_minute"
            ],
            "type": "object"
          },
          "mode": {
            "description": "open: everyone may do everything; token: only the teacher (the token) writes; students: a lab class, each student owns their runs",
            "enum": [
              "open",
              "token",
              "students"
            ],
            "type": "string"
          }
        },
        "required": [
          "mode",
          "identity"
        ],
        "type": "object"
      },
      "SessionRequest": {
        "additionalProperties": false,
        "properties": {
          "name": {
            "description": "1 to 40 characters after trimming white space, no control characters",
            "type": "string"
          }
        },
        "required": [
          "name"
        ],
        "type": "object"
      },
      "Sets7": {
        "items": {
          "$ref": "#/components/schemas/NumberOrNull"
        },
        "maxItems": 7,
        "minItems": 7,
        "type": "array"
      },
      "Status": {
        "description": "grounded: ran to its end resting on the ground with the reference above it (not completed)",
        "enum": [
          "queued",
          "running",
          "completed",
          "diverged",
          "grounded",
          "cancelled",
          "failed",
          "interrupted"
        ],
        "type": "string"
      },
      "StudentId": {
        "description": "128 random bits, hex",
        "pattern": "^[0-9a-f]{32}$",
        "type": "string"
      },
      "Sweep": {
        "allOf": [
          {
            "$ref": "#/components/schemas/SweepSummary"
          }
        ],
        "properties": {
          "aggregates": {
            "description": "absent with ?aggregates=false",
            "properties": {
              "controllers": {
                "items": {
                  "properties": {
                    "causes": {
                      "additionalProperties": {
                        "type": "integer"
                      },
                      "description": "the diverged and grounded flights by the judge's cause (true plant): infeasible, saturated, grounded, unstable",
                      "type": "object"
                    },
                    "completed": {
                      "type": "integer"
                    },
                    "crashed": {
                      "type": "integer"
                    },
                    "diverged": {
                      "type": "integer"
                    },
                    "flights": {
                      "type": "integer"
                    },
                    "grounded": {
                      "type": "integer"
                    },
                    "label": {
                      "type": "string"
                    },
                    "metrics": {
                      "additionalProperties": {
                        "$ref": "#/components/schemas/Quantiles"
                      },
                      "type": "object"
                    },
                    "success_ci95": {
                      "type": "array"
                    },
                    "success_rate": {
                      "type": [
                        "number",
                        "null"
                      ]
                    },
                    "successes": {
                      "type": "integer"
                    }
                  },
                  "required": [
                    "label",
                    "flights",
                    "success_rate",
                    "success_ci95",
                    "metrics"
                  ],
                  "type": "object"
                },
                "type": "array"
              },
              "paired": {
                "description": "controller a minus controller b on the same cases, per metric: n, mean, sd, ci95",
                "type": "array"
              },
              "worst": {
                "type": "array"
              }
            },
            "type": "object"
          },
          "controllers": {
            "description": "labels; a flight's controller_index indexes this",
            "items": {
              "type": "string"
            },
            "type": "array"
          },
          "metrics": {
            "items": {
              "type": "string"
            },
            "type": "array"
          },
          "params": {
            "description": "the pointers a case sets",
            "items": {
              "type": "string"
            },
            "type": "array"
          }
        },
        "required": [
          "spec",
          "controllers",
          "metrics",
          "params"
        ],
        "type": "object"
      },
      "SweepLinks": {
        "additionalProperties": false,
        "properties": {
          "cancel": {
            "type": "string"
          },
          "cases": {
            "type": "string"
          },
          "progress": {
            "type": "string"
          },
          "results_csv": {
            "type": "string"
          },
          "self": {
            "type": "string"
          }
        },
        "required": [
          "self",
          "cases",
          "results_csv",
          "progress",
          "cancel"
        ],
        "type": "object"
      },
      "SweepProgress": {
        "additionalProperties": false,
        "properties": {
          "cases_done": {
            "minimum": 0,
            "type": "integer"
          },
          "cases_total": {
            "minimum": 0,
            "type": "integer"
          },
          "completed": {
            "minimum": 0,
            "type": "integer"
          },
          "crashed": {
            "minimum": 0,
            "type": "integer"
          },
          "diverged": {
            "minimum": 0,
            "type": "integer"
          },
          "elapsed_s": {
            "description": "[s] while running, since this flying began; once over, finished_at - started_at, which span the flying only: a resumed sweep's include the pause, a sweep merged or imported from files runs from the earliest start to the latest finish of the files that brought its flights, and an import that adds no flight changes neither (0 when unknown)",
            "minimum": 0,
            "type": "number"
          },
          "eta_s": {
            "description": "time left at the current rate [s], while running",
            "type": [
              "number",
              "null"
            ]
          },
          "flights_done": {
            "minimum": 0,
            "type": "integer"
          },
          "flights_total": {
            "minimum": 0,
            "type": "integer"
          },
          "fraction": {
            "maximum": 1,
            "minimum": 0,
            "type": "number"
          },
          "grounded": {
            "minimum": 0,
            "type": "integer"
          },
          "queue_position": {
            "description": "while queued: 1 is next; else 0",
            "minimum": 0,
            "type": "integer"
          },
          "rate_flights_per_s": {
            "description": "flights per second [1/s]: while running, of this flying; once over, flights recorded / elapsed_s",
            "minimum": 0,
            "type": "number"
          },
          "status": {
            "$ref": "#/components/schemas/Status"
          }
        },
        "required": [
          "status",
          "flights_done",
          "flights_total",
          "fraction",
          "cases_done",
          "cases_total",
          "completed",
          "diverged",
          "grounded",
          "crashed",
          "rate_flights_per_s",
          "elapsed_s",
          "eta_s",
          "queue_position"
        ],
        "type": "object"
      },
      "SweepSpec": {
        "description": "many flights from one run config: base (a run config with scenario), controllers (each case flown by each, on the same draws), grid (JSON Pointer -> values, full factorial), random {n, seed, draws: pointer -> {dist: uniform|normal|loguniform|integer|choice, min, max, mean, sd, values}}, metrics, success {max_abs_error: {axis: m}}, telemetry (none | {every: N} | failures), max_cases. Every flight is validated as a run config before anything flies; errors name the spec's pointer.",
        "properties": {
          "base": {
            "type": "object"
          },
          "controllers": {
            "type": "array"
          },
          "grid": {
            "type": "object"
          },
          "max_cases": {
            "minimum": 1,
            "type": "integer"
          },
          "metrics": {
            "items": {
              "type": "string"
            },
            "type": "array"
          },
          "name": {
            "type": "string"
          },
          "random": {
            "type": "object"
          },
          "success": {
            "type": "object"
          },
          "telemetry": {}
        },
        "required": [
          "base"
        ],
        "type": "object"
      },
      "SweepSummary": {
        "properties": {
          "created_at": {
            "type": "number"
          },
          "error": {
            "type": [
              "string",
              "null"
            ]
          },
          "finished_at": {
            "type": [
              "number",
              "null"
            ]
          },
          "flights_recorded": {
            "type": "integer"
          },
          "git_commit": {
            "type": "string"
          },
          "id": {
            "$ref": "#/components/schemas/RunId"
          },
          "links": {
            "$ref": "#/components/schemas/SweepLinks"
          },
          "n_cases": {
            "type": "integer"
          },
          "n_flights": {
            "type": "integer"
          },
          "name": {
            "type": "string"
          },
          "owner": {
            "$ref": "#/components/schemas/Owner"
          },
          "progress": {
            "$ref": "#/components/schemas/SweepProgress"
          },
          "shard_count": {
            "type": "integer"
          },
          "shard_flights": {
            "type": "integer"
          },
          "shard_index": {
            "type": "integer"
          },
          "spec": {
            "description": "the normalised spec",
            "type": "object"
          },
          "spec_hash": {
            "type": "string"
          },
          "started_at": {
            "type": [
              "number",
              "null"
            ]
          },
          "status": {
            "$ref": "#/components/schemas/Status"
          },
          "version": {
            "type": "string"
          }
        },
        "required": [
          "id",
          "name",
          "status",
          "spec_hash",
          "created_at",
          "started_at",
          "finished_at",
          "n_cases",
          "n_flights",
          "flights_recorded",
          "error",
          "progress",
          "links"
        ],
        "type": "object"
      },
      "Telemetry": {
        "additionalProperties": false,
        "properties": {
          "columns": {
            "items": {
              "type": "string"
            },
            "type": "array"
          },
          "rows": {
            "items": {
              "items": {
                "type": [
                  "number",
                  "null"
                ]
              },
              "type": "array"
            },
            "type": "array"
          }
        },
        "required": [
          "columns",
          "rows"
        ],
        "type": "object"
      },
      "TelemetryColumn": {
        "additionalProperties": false,
        "properties": {
          "battery_only": {
            "description": "recorded only by runs on a battery (battery.enabled), last, after the commanded thrusts F_cmd1..F_cmd8",
            "type": "boolean"
          },
          "description": {
            "type": "string"
          },
          "estimates_only": {
            "description": "recorded only by controllers with estimates (it2_adaptive, t1_adaptive)",
            "type": "boolean"
          },
          "estimator_only": {
            "description": "recorded only by runs with an estimator (estimator.type ekf), after every other column but the commanded thrusts F_cmd1..F_cmd8 every run ends with; meas_dx, meas_dy, meas_dz with sensors.model imu_gnss only",
            "type": "boolean"
          },
          "group": {
            "enum": [
              "time",
              "position",
              "velocity",
              "attitude",
              "angular_rate",
              "reference",
              "control",
              "thrust",
              "disturbance",
              "plant",
              "sliding",
              "estimate",
              "estimate_interval",
              "measurement",
              "estimated_state",
              "covariance",
              "thrust_commanded",
              "battery"
            ],
            "type": "string"
          },
          "name": {
            "description": "as in the CSV header and the JSON columns",
            "type": "string"
          },
          "unit": {
            "description": "SI unit; 1 for a dimensionless value",
            "type": "string"
          }
        },
        "required": [
          "name",
          "unit",
          "description",
          "group",
          "estimates_only",
          "estimator_only",
          "battery_only"
        ],
        "type": "object"
      },
      "TelemetryColumns": {
        "additionalProperties": false,
        "properties": {
          "columns": {
            "description": "every column in row (CSV) order; a run without estimates has those with estimates_only false, in the same order; a run without an estimator none with estimator_only true; a run without a battery none with battery_only true",
            "items": {
              "$ref": "#/components/schemas/TelemetryColumn"
            },
            "type": "array"
          }
        },
        "required": [
          "columns"
        ],
        "type": "object"
      },
      "TypeReduced": {
        "description": "yl = θ_Lᵀξ_L, yr = θ_Rᵀξ_R; kl, kr: the switch points, how many rules in ascending order of θ take their upper (left end) or lower (right end) firing; value = (yl + yr) / 2",
        "properties": {
          "kl": {
            "maximum": 49,
            "minimum": 0,
            "type": "integer"
          },
          "kr": {
            "maximum": 49,
            "minimum": 0,
            "type": "integer"
          },
          "value": {
            "$ref": "#/components/schemas/NumberOrNull"
          },
          "yl": {
            "$ref": "#/components/schemas/NumberOrNull"
          },
          "yr": {
            "$ref": "#/components/schemas/NumberOrNull"
          }
        },
        "required": [
          "yl",
          "yr",
          "kl",
          "kr",
          "value"
        ],
        "type": "object"
      }
    },
    "securitySchemes": {
      "bearer": {
        "scheme": "bearer",
        "type": "http"
      },
      "student": {
        "description": "a student's identity in a lab class (POST /api/session)",
        "in": "cookie",
        "name": "octosim_student",
        "type": "apiKey"
      }
    }
  },
  "info": {
    "description": "Errors are application/problem+json (RFC 9457) with errors: [{pointer, detail}] naming each bad field of a body as a JSON Pointer, or [{parameter, detail}] naming a bad query parameter (problem type urn:octosim:problem:bad-parameter). With --token, POST and DELETE need Authorization: Bearer <token>. Live runs stream over the WebSocket /api/runs/{id}/stream (messages: components.schemas.ServerMessage, ClientMessage). With --students (a lab class, with --token as the teacher's), a student's identity is the octosim_student cookie from POST /api/session: students create runs and sweeps, which are theirs, and only their owner or the teacher may command, cancel or delete them (403 not-owner); per-student limits answer 429 with Retry-After.",
    "summary": "A coaxial octorotor flown by an interval type-2 fuzzy adaptive controller, simulated on a server.",
    "title": "octosim",
    "version": "0.1.0"
  },
  "jsonSchemaDialect": "https://json-schema.org/draft/2020-12/schema",
  "openapi": "3.1.0",
  "paths": {
    "/api/class": {
      "get": {
        "description": "Built from the engine's live state (no store read per row): each run's status, the tracking error at its latest row and a short x-y trace. Cheap enough to poll at 1-2 Hz with a hundred live runs.",
        "operationId": "getClass",
        "parameters": [
          {
            "description": "at most this many trace points per run",
            "in": "query",
            "name": "points",
            "schema": {
              "default": 120,
              "maximum": 200,
              "minimum": 2,
              "type": "integer"
            }
          },
          {
            "description": "the trace's span [s of simulated time], back from the latest row",
            "in": "query",
            "name": "window",
            "schema": {
              "default": 30,
              "exclusiveMinimum": 0,
              "maximum": 600,
              "type": "number"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/ClassView"
                }
              }
            },
            "description": "the tiles"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "every live run (queued or running) as a tile of the teacher's class view, oldest first"
      }
    },
    "/api/class/commands": {
      "post": {
        "description": "Queued runs have no flight yet and are left out. With --token (and in students mode) only the teacher's token may send it.",
        "operationId": "broadcastCommand",
        "requestBody": {
          "content": {
            "application/json": {
              "schema": {
                "$ref": "#/components/schemas/Command"
              }
            }
          },
          "required": true
        },
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Broadcast"
                }
              }
            },
            "description": "sent; one ack per running run"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "413": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          }
        ],
        "summary": "one live command (as POST /api/runs/{id}/commands) to every running run; each records it as its own event"
      }
    },
    "/api/compare": {
      "get": {
        "operationId": "compareRuns",
        "parameters": [
          {
            "description": "comma-separated run ids (at most 20)",
            "in": "query",
            "name": "ids",
            "required": true,
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Compare"
                }
              }
            },
            "description": "metrics side by side"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "metrics of several runs side by side"
      }
    },
    "/api/controllers": {
      "get": {
        "operationId": "listControllers",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Controllers"
                }
              }
            },
            "description": "controllers"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "controller types with their full default configs"
      }
    },
    "/api/foxglove": {
      "get": {
        "description": "As /api/runs/{id}/foxglove, for every run queued or flying: its topics prefixed /runs/{id} and its frames {id}/base_link under one world, advertised when the run appears and unadvertised when it ends, so a viewer stays connected while runs come and go. No time capability (each run has its own clock); commands on /runs/{id}/commands. With --students, a student's socket (their cookie at the upgrade) may command the runs they own; a command to another's is answered with an error naming its owner.",
        "operationId": "openFoxgloveAll",
        "parameters": [
          {
            "description": "the server's token: lets this socket publish commands",
            "in": "query",
            "name": "token",
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "101": {
            "description": "switching to WebSocket"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          },
          "503": {
            "$ref": "#/components/responses/Problem"
          },
          "default": {
            "content": {
              "application/problem+json": {
                "schema": {
                  "$ref": "#/components/schemas/Problem"
                }
              }
            },
            "description": "any other answer is an error: 101 is the only success of an upgrade"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "WebSocket upgrade: every live run on the Foxglove WebSocket protocol, each under /runs/{id}/"
      }
    },
    "/api/health": {
      "get": {
        "operationId": "getHealth",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Health"
                }
              }
            },
            "description": "alive"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "liveness, version, workers, queue depth"
      }
    },
    "/api/labels": {
      "get": {
        "description": "The table the dashboard labels metrics and sweep axes with, and the README's metric list is rendered from (`octosim labels` prints the same). It changes only with the server's build: it carries an ETag, and a request whose If-None-Match names it is answered 304.",
        "operationId": "getLabels",
        "parameters": [
          {
            "description": "the ETag of a copy the client has",
            "in": "header",
            "name": "If-None-Match",
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Labels"
                }
              }
            },
            "description": "the labels",
            "headers": {
              "Cache-Control": {
                "schema": {
                  "const": "no-cache"
                }
              },
              "ETag": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "304": {
            "description": "the client's copy is current",
            "headers": {
              "ETag": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "every metric and config field with its human label and unit"
      }
    },
    "/api/lessons": {
      "get": {
        "operationId": "listLessons",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/LessonList"
                }
              }
            },
            "description": "the lessons"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "the lessons of the server's lessons folder (serve --lessons), and the files left out with why"
      }
    },
    "/api/lessons/{id}": {
      "get": {
        "operationId": "getLesson",
        "parameters": [
          {
            "in": "path",
            "name": "id",
            "required": true,
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Lesson"
                }
              }
            },
            "description": "the lesson"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "one lesson: its runs, knobs, panels to watch and questions with their answers' templates"
      }
    },
    "/api/openapi.json": {
      "get": {
        "operationId": "getOpenapi",
        "responses": {
          "200": {
            "content": {
              "application/json": {}
            },
            "description": "OpenAPI 3.1"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "this document"
      }
    },
    "/api/runs": {
      "get": {
        "operationId": "listRuns",
        "parameters": [
          {
            "in": "query",
            "name": "status",
            "schema": {
              "$ref": "#/components/schemas/Status"
            }
          },
          {
            "in": "query",
            "name": "limit",
            "schema": {
              "default": 50,
              "maximum": 1000,
              "minimum": 1,
              "type": "integer"
            }
          },
          {
            "description": "next_cursor of the previous page, as given; a cursor the server did not issue is answered 400 naming cursor",
            "in": "query",
            "name": "cursor",
            "schema": {
              "type": "string"
            }
          },
          {
            "description": "only this student's runs: their id, or me (the caller's own, which needs a student identity); anything else is a 400 naming owner",
            "in": "query",
            "name": "owner",
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/RunList"
                }
              }
            },
            "description": "a page of runs"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "runs, newest first, with their headline metrics and event counts"
      },
      "post": {
        "operationId": "createRun",
        "requestBody": {
          "content": {
            "application/json": {
              "schema": {
                "$ref": "#/components/schemas/RunConfig"
              }
            }
          },
          "required": false
        },
        "responses": {
          "201": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/RunCreated"
                }
              }
            },
            "description": "queued",
            "headers": {
              "Location": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "413": {
            "$ref": "#/components/responses/Problem"
          },
          "415": {
            "$ref": "#/components/responses/Problem"
          },
          "429": {
            "$ref": "#/components/responses/RetryLater"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          },
          "503": {
            "$ref": "#/components/responses/RetryLater"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "validate a config and queue a run"
      }
    },
    "/api/runs/{id}": {
      "delete": {
        "operationId": "deleteRun",
        "responses": {
          "204": {
            "description": "deleted"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "remove a finished run and its data"
      },
      "get": {
        "operationId": "getRun",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Run"
                }
              }
            },
            "description": "the run"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "config, status, progress, timings, metrics, error and events of a run"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/RunId"
        }
      ]
    },
    "/api/runs/{id}/cancel": {
      "parameters": [
        {
          "$ref": "#/components/parameters/RunId"
        }
      ],
      "post": {
        "operationId": "cancelRun",
        "responses": {
          "202": {
            "description": "cancelling"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "stop a queued or running run"
      }
    },
    "/api/runs/{id}/commands": {
      "parameters": [
        {
          "$ref": "#/components/parameters/RunId"
        }
      ],
      "post": {
        "operationId": "sendCommand",
        "requestBody": {
          "content": {
            "application/json": {
              "schema": {
                "$ref": "#/components/schemas/Command"
              }
            }
          },
          "required": true
        },
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Ack"
                }
              }
            },
            "description": "applied"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "413": {
            "$ref": "#/components/responses/Problem"
          },
          "422": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          },
          "504": {
            "$ref": "#/components/responses/Problem"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "a live command to a queued or running run (the WebSocket's command message)"
      }
    },
    "/api/runs/{id}/foxglove": {
      "get": {
        "description": "Subprotocol foxglove.sdk.v1 or foxglove.websocket.v1 (the first offered is chosen; any other is a 400). serverInfo (capabilities time, clientPublish), advertise of the MCAP export's topics (/tf, /scene, /state, /reference, /thrusts, /disturbance, /plant, /controller, /events, /metrics; JSON with JSON Schemas), subscribe/unsubscribe, binary MessageData (log time = the run's start + t, ns) and Time. Commands published on a client channel /commands (JSON, as POST /api/runs/{id}/commands) need the token when the server has one. A finished run is a 409 (open its MCAP file instead). With --students, a student's socket (their cookie at the upgrade) may command the runs they own; a command to another's is answered with an error naming its owner.",
        "operationId": "openFoxglove",
        "parameters": [
          {
            "description": "the server's token: lets this socket publish commands",
            "in": "query",
            "name": "token",
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "101": {
            "description": "switching to WebSocket"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          },
          "503": {
            "$ref": "#/components/responses/Problem"
          },
          "default": {
            "content": {
              "application/problem+json": {
                "schema": {
                  "$ref": "#/components/schemas/Problem"
                }
              }
            },
            "description": "any other answer is an error: 101 is the only success of an upgrade"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "WebSocket upgrade: the live run on the Foxglove WebSocket protocol (Foxglove, Lichtblick, PlotJuggler)"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/RunId"
        }
      ]
    },
    "/api/runs/{id}/internals": {
      "get": {
        "description": "The run's stored config is flown again to that step (runs are deterministic) on the service's executor, which costs the CPU time of the flight up to t (about 0.25 s for the 120 s paper run; the service keeps its last few re-flights and flies on from them when t moves forward), and the re-flight is checked bit for bit against the stored telemetry row recorded at or before the step (rows are kept every record_every steps): the header Octosim-Checked-Row-T gives that row's t, and is absent when the row is not stored yet. A run changed by live commands is not reproduced by its config: 409.",
        "operationId": "getInternals",
        "parameters": [
          {
            "in": "query",
            "name": "axis",
            "required": true,
            "schema": {
              "$ref": "#/components/schemas/Axis"
            }
          },
          {
            "description": "simulated seconds, in [0, the run's end] (a live run's duration)",
            "in": "query",
            "name": "t",
            "required": true,
            "schema": {
              "type": "number"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "allOf": [
                    {
                      "$ref": "#/components/schemas/Internals"
                    },
                    {
                      "required": [
                        "run"
                      ]
                    }
                  ]
                }
              }
            },
            "description": "the internals",
            "headers": {
              "Octosim-Checked-Row-T": {
                "description": "the t of the stored row the re-flight reproduced bit for bit",
                "schema": {
                  "type": "number"
                }
              }
            }
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "one subsystem's controller internals at the control step nearest t"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/RunId"
        }
      ]
    },
    "/api/runs/{id}/stream": {
      "get": {
        "description": "Anyone may watch. With --token, the socket may send commands only when the upgrade carries Authorization: Bearer <token> or ?token=<token>. With --students, a student's socket (their cookie at the upgrade) may command the runs they own; a command to another's is answered with an error naming its owner.",
        "operationId": "openStream",
        "parameters": [
          {
            "description": "the server's token, for clients that cannot set Authorization on a WebSocket: lets this socket send commands",
            "in": "query",
            "name": "token",
            "schema": {
              "type": "string"
            }
          },
          {
            "description": "send this axis's controller internals from the start (as the InternalsRequest message does); another value is a 400",
            "in": "query",
            "name": "internals",
            "schema": {
              "$ref": "#/components/schemas/Axis"
            }
          }
        ],
        "responses": {
          "101": {
            "description": "switching to WebSocket"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "426": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          },
          "503": {
            "$ref": "#/components/responses/Problem"
          },
          "default": {
            "content": {
              "application/problem+json": {
                "schema": {
                  "$ref": "#/components/schemas/Problem"
                }
              }
            },
            "description": "any other answer is an error: 101 is the only success of an upgrade"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "WebSocket upgrade: hello, frames, events, acks, internals, end (ServerMessage); accepts ClientMessage"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/RunId"
        }
      ]
    },
    "/api/runs/{id}/telemetry": {
      "get": {
        "description": "The body is written while the store is read in batches, with chunked transfer encoding (no Content-Length), so a download of any length holds little memory on the server. A 400 names the bad query parameter (format, from, to, every, compression or profile). format=mcap gives an MCAP file (https://mcap.dev) for Foxglove, Lichtblick and PlotJuggler: JSON messages with JSON Schemas on the topics /tf, /scene, /state, /reference, /thrusts, /disturbance, /plant, /controller, /events and /metrics, each stamped with the run's wall-clock start (started_at, else created_at) plus its simulated time, in nanoseconds; it is never gzip-compressed (its chunks are zstd-compressed instead).",
        "operationId": "getTelemetry",
        "parameters": [
          {
            "in": "query",
            "name": "format",
            "schema": {
              "default": "json",
              "enum": [
                "json",
                "csv",
                "mcap"
              ],
              "type": "string"
            }
          },
          {
            "description": "format=mcap only: the chunk compression; zstd by default when the server is built with libzstd, else none",
            "in": "query",
            "name": "compression",
            "schema": {
              "enum": [
                "zstd",
                "none"
              ],
              "type": "string"
            }
          },
          {
            "description": "format=mcap only: the profile named in the file's Header (none by default)",
            "in": "query",
            "name": "profile",
            "schema": {
              "enum": [
                "",
                "foxglove"
              ],
              "type": "string"
            }
          },
          {
            "description": "simulated seconds, inclusive",
            "in": "query",
            "name": "from",
            "schema": {
              "type": "number"
            }
          },
          {
            "description": "simulated seconds, inclusive",
            "in": "query",
            "name": "to",
            "schema": {
              "type": "number"
            }
          },
          {
            "description": "keep every N-th row",
            "in": "query",
            "name": "every",
            "schema": {
              "default": 1,
              "maximum": 1000000,
              "minimum": 1,
              "type": "integer"
            }
          },
          {
            "description": "with gzip among the codings, the body is gzip-compressed (Content-Encoding: gzip)",
            "in": "header",
            "name": "Accept-Encoding",
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Telemetry"
                }
              },
              "application/vnd.mcap": {
                "schema": {
                  "description": "an MCAP file: chunks with message indexes, then the summary (schemas, channels, statistics, chunk indexes) and the footer",
                  "format": "binary",
                  "type": "string"
                }
              },
              "text/csv": {
                "schema": {
                  "description": "a header line of column names, then one line per row, numbers shortest round-trip",
                  "type": "string"
                }
              }
            },
            "description": "rows, as JSON (format=json), CSV (format=csv) or an MCAP file (format=mcap)",
            "headers": {
              "Content-Encoding": {
                "description": "gzip when the request's Accept-Encoding names gzip; absent otherwise",
                "schema": {
                  "enum": [
                    "gzip"
                  ],
                  "type": "string"
                }
              }
            }
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "recorded rows"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/RunId"
        }
      ]
    },
    "/api/scenarios": {
      "get": {
        "operationId": "listScenarios",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Scenarios"
                }
              }
            },
            "description": "presets"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "the presets with their full configs"
      }
    },
    "/api/session": {
      "delete": {
        "operationId": "deleteSession",
        "responses": {
          "204": {
            "description": "cleared",
            "headers": {
              "Set-Cookie": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "forget this browser's identity (the cookie is cleared; its runs stay its owner's)"
      },
      "get": {
        "operationId": "getSession",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Session"
                }
              }
            },
            "description": "the mode and the identity"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "the server's mode and who this request comes from"
      },
      "post": {
        "description": "Answers with Set-Cookie: octosim_student=base64url(payload).base64url(HMAC-SHA-256(key, payload)); Max-Age=604800; Path=/; HttpOnly; SameSite=Strict. The payload is {v, id, name, iat}; the key is the server's, kept in its database (a restart keeps identities valid). A browser that already has an identity keeps its id (and its runs) under the new name. 409 when the server is not in students mode; 403 from another site's Origin.",
        "operationId": "createSession",
        "requestBody": {
          "content": {
            "application/json": {
              "schema": {
                "$ref": "#/components/schemas/SessionRequest"
              }
            }
          },
          "required": true
        },
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Session"
                }
              }
            },
            "description": "the same identity, renamed",
            "headers": {
              "Set-Cookie": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "201": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Session"
                }
              }
            },
            "description": "a new identity",
            "headers": {
              "Set-Cookie": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "413": {
            "$ref": "#/components/responses/Problem"
          },
          "415": {
            "$ref": "#/components/responses/Problem"
          },
          "429": {
            "$ref": "#/components/responses/RetryLater"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "a lab class: give this browser a student identity (or a new name for the one it has)"
      }
    },
    "/api/sweeps": {
      "get": {
        "operationId": "listSweeps",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "properties": {
                    "sweeps": {
                      "items": {
                        "$ref": "#/components/schemas/SweepSummary"
                      },
                      "type": "array"
                    }
                  },
                  "required": [
                    "sweeps"
                  ],
                  "type": "object"
                }
              }
            },
            "description": "sweeps"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "every sweep, newest first"
      },
      "post": {
        "operationId": "createSweep",
        "requestBody": {
          "content": {
            "application/json": {
              "schema": {
                "$ref": "#/components/schemas/SweepSpec"
              }
            }
          },
          "description": "a spec of up to 4 MiB (other JSON bodies: 64 KiB)",
          "required": true
        },
        "responses": {
          "202": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/SweepSummary"
                }
              }
            },
            "description": "queued"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "413": {
            "content": {
              "application/problem+json": {
                "schema": {
                  "$ref": "#/components/schemas/Problem"
                }
              }
            },
            "description": "the spec is larger than 4 MiB (type urn:octosim:problem:body-too-large)"
          },
          "415": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          },
          "503": {
            "$ref": "#/components/responses/Problem"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "queue a sweep (validated whole first)"
      }
    },
    "/api/sweeps/import": {
      "post": {
        "operationId": "importSweep",
        "requestBody": {
          "content": {
            "application/octet-stream": {
              "schema": {
                "format": "binary",
                "type": "string"
              }
            },
            "application/vnd.sqlite3": {
              "schema": {
                "format": "binary",
                "type": "string"
              }
            }
          },
          "required": true
        },
        "responses": {
          "201": {
            "content": {
              "application/json": {
                "schema": {
                  "properties": {
                    "flights_added": {
                      "type": "integer"
                    },
                    "ids": {
                      "items": {
                        "$ref": "#/components/schemas/RunId"
                      },
                      "type": "array"
                    },
                    "links": {
                      "type": "array"
                    }
                  },
                  "required": [
                    "ids",
                    "flights_added"
                  ],
                  "type": "object"
                }
              }
            },
            "description": "imported"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "413": {
            "$ref": "#/components/responses/Problem"
          },
          "415": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          }
        ],
        "summary": "add the sweeps of a sweep file (octosim sweep run/merge's sweep.db) to the server: idempotent"
      }
    },
    "/api/sweeps/{id}": {
      "delete": {
        "operationId": "deleteSweep",
        "responses": {
          "204": {
            "description": "deleted"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "delete a finished sweep, its flights and their kept runs"
      },
      "get": {
        "operationId": "getSweep",
        "parameters": [
          {
            "description": "false: without them (cheaper)",
            "in": "query",
            "name": "aggregates",
            "schema": {
              "type": "boolean"
            }
          },
          {
            "description": "the metric ranking the worst flights (default: the first)",
            "in": "query",
            "name": "worst_by",
            "schema": {
              "type": "string"
            }
          },
          {
            "in": "query",
            "name": "worst_n",
            "schema": {
              "maximum": 1000,
              "minimum": 0,
              "type": "integer"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Sweep"
                }
              }
            },
            "description": "the sweep"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "a sweep: progress, spec, aggregates per controller and paired, worst flights"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/SweepId"
        }
      ]
    },
    "/api/sweeps/{id}/cancel": {
      "parameters": [
        {
          "$ref": "#/components/parameters/SweepId"
        }
      ],
      "post": {
        "operationId": "cancelSweep",
        "responses": {
          "202": {
            "description": "cancelling"
          },
          "401": {
            "$ref": "#/components/responses/Problem"
          },
          "403": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "409": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [
          {},
          {
            "bearer": []
          },
          {
            "student": []
          }
        ],
        "summary": "stop a queued or running sweep (its recorded flights stay)"
      }
    },
    "/api/sweeps/{id}/cases": {
      "get": {
        "operationId": "listSweepCases",
        "parameters": [
          {
            "description": "case (default) or one of the sweep's metrics; undefined values last",
            "in": "query",
            "name": "sort",
            "schema": {
              "type": "string"
            }
          },
          {
            "in": "query",
            "name": "order",
            "schema": {
              "enum": [
                "asc",
                "desc"
              ],
              "type": "string"
            }
          },
          {
            "description": "one controller's flights: its label (as in the sweep's controllers, e.g. pid or pid#2) or its index (0, 1, ...)",
            "in": "query",
            "name": "controller",
            "schema": {
              "type": "string"
            }
          },
          {
            "in": "query",
            "name": "status",
            "schema": {
              "enum": [
                "completed",
                "diverged",
                "grounded",
                "crashed"
              ],
              "type": "string"
            }
          },
          {
            "in": "query",
            "name": "limit",
            "schema": {
              "maximum": 1000,
              "minimum": 1,
              "type": "integer"
            }
          },
          {
            "in": "query",
            "name": "offset",
            "schema": {
              "minimum": 0,
              "type": "integer"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "properties": {
                    "cases": {
                      "items": {
                        "$ref": "#/components/schemas/Flight"
                      },
                      "type": "array"
                    },
                    "offset": {
                      "type": "integer"
                    },
                    "total": {
                      "type": "integer"
                    }
                  },
                  "required": [
                    "total",
                    "offset",
                    "cases"
                  ],
                  "type": "object"
                }
              }
            },
            "description": "a page"
          },
          "400": {
            "$ref": "#/components/responses/Problem"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "the recorded flights, paged, sortable by any of the sweep's metrics"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/SweepId"
        }
      ]
    },
    "/api/sweeps/{id}/cases/{case}/{controller}": {
      "get": {
        "operationId": "getSweepFlight",
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/Flight"
                }
              }
            },
            "description": "the flight"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "one flight with its run config"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/SweepId"
        },
        {
          "in": "path",
          "name": "case",
          "required": true,
          "schema": {
            "minimum": 0,
            "type": "integer"
          }
        },
        {
          "description": "its label in the sweep's controllers (percent-encoded: pid%232) or its index",
          "in": "path",
          "name": "controller",
          "required": true,
          "schema": {
            "type": "string"
          }
        }
      ]
    },
    "/api/sweeps/{id}/progress": {
      "get": {
        "operationId": "streamSweepProgress",
        "responses": {
          "200": {
            "content": {
              "text/event-stream": {
                "schema": {
                  "type": "string"
                }
              }
            },
            "description": "an event stream"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "server-sent events: `progress` (SweepProgress) on each change, `end` ({status}) once the sweep is over"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/SweepId"
        }
      ]
    },
    "/api/sweeps/{id}/results.csv": {
      "get": {
        "operationId": "getSweepCsv",
        "responses": {
          "200": {
            "content": {
              "text/csv": {
                "schema": {
                  "type": "string"
                }
              }
            },
            "description": "CSV"
          },
          "404": {
            "$ref": "#/components/responses/Problem"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "one row per flight (case, controller, parameters, status, success, metrics, error), streamed; the same as octosim sweep report --csv"
      },
      "parameters": [
        {
          "$ref": "#/components/parameters/SweepId"
        }
      ]
    },
    "/api/telemetry/columns": {
      "get": {
        "description": "The same table as the README's Telemetry columns. The body changes only with the server's build: it carries an ETag, and a request whose If-None-Match names it is answered 304.",
        "operationId": "listTelemetryColumns",
        "parameters": [
          {
            "description": "the ETag of a copy the client has",
            "in": "header",
            "name": "If-None-Match",
            "schema": {
              "type": "string"
            }
          }
        ],
        "responses": {
          "200": {
            "content": {
              "application/json": {
                "schema": {
                  "$ref": "#/components/schemas/TelemetryColumns"
                }
              }
            },
            "description": "the columns",
            "headers": {
              "Cache-Control": {
                "schema": {
                  "const": "no-cache"
                }
              },
              "ETag": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "304": {
            "description": "the client's copy is current",
            "headers": {
              "ETag": {
                "schema": {
                  "type": "string"
                }
              }
            }
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "every telemetry column with its unit and description, in CSV order"
      }
    },
    "/metrics": {
      "get": {
        "operationId": "getMetrics",
        "responses": {
          "200": {
            "content": {
              "text/plain": {}
            },
            "description": "metrics"
          },
          "431": {
            "$ref": "#/components/responses/HeadersTooLarge"
          }
        },
        "security": [],
        "summary": "Prometheus text: runs by status, queue depth, busy workers, steps/s, WebSocket clients, dropped frames, HTTP requests by code"
      }
    }
  },
  "servers": [
    {
      "url": "/"
    }
  ]
}
