# fcs-bridge (docs/BRIDGE.md): the Foxglove WebSocket server and its dashboard page. A file kind of
# the config schema (docs/CONFIG.md lists the keys; `fcs-config check bridge FILE`); the page gets
# the dashboard section through the server's serverInfo metadata. Every bound protects the loop: the
# DDS side only ever appends to a bounded queue and never waits for a client.
bus_queue_max_samples: 20000            # DDS listeners -> websocket thread; full: the oldest sample is dropped
                                        # (2 s of a lockstep run: five loop samples a step at ~2000 steps/s)
client_queue_max_messages: 20000        # per client, waiting to be handed to the socket; full: the oldest is dropped
                                        # (2 s of a lockstep run for a client of every topic)
client_queue_max_bytes: 4194304         # and at most this many bytes of them (4 MiB)
socket_buffer_max_bytes: 524288         # per client: hand websocketpp no more while it has this much unsent
socket_send_buffer_bytes: 262144        # per client: the TCP socket's kernel send buffer (SO_SNDBUF, fixed:
                                        # autotuned, it would hold megabytes for a client that stopped reading)
dispatch_period_ms: 5                   # the websocket thread takes the bus queue and fills the sockets this often
time_period_ms: 50                      # sim time (time message, opcode 0x02) to each client at most this often
drop_status_period_ms: 1000             # a client that lost messages is told so at most this often
stall_report_ms: 250                    # the bridge got no CPU this long (its dispatch that late): every client is
                                        # told, as it is of steps missing on the bus (its DDS threads starved too)
dashboard:                              # web/dashboard (sent as serverInfo metadata "dashboard.<key>")
  redraw_rate_hz: 30                    # plots are redrawn from the buffer at most this often
  table_refresh_hz: 5                   # the tables (services, health, rates, sim time) at most this often
  history_s: 20                         # sim time shown by the plots (the paper scenarios are 20 s long)
  line_gap_s: 0.05                      # plot samples further apart than this are not joined (50 steps): the
                                        # gap shows messages the bridge dropped for a page that fell behind
  rate_window_s: 1                      # message rates per topic: counted over this wall-clock window
  status_alive_timeout_s: 1             # a service whose last status is older than this shows as not alive
                                        # (services publish every status_period_ms = 200 ms)
  events_shown: 100                     # the events table keeps the newest this many fcs/event samples
