# openapi-python-client settings for clients/python/generate.sh.
# NDJSON streams are read line by line by the hand-written layer (geardyn_client.streams);
# the generated endpoint functions see them as raw bytes. Text formats the generator does
# not know by name (SVG figures, OpenMetrics) are text. A new media type in the document
# makes generate.sh fail ("Unsupported content_type") until it is mapped here.
content_type_overrides:
  application/x-ndjson: application/octet-stream
  image/svg+xml: text/plain
  application/openmetrics-text: text/plain
literal_enums: true
package_name_override: generated
