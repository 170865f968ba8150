-- A key's default webhook (docs/webhooks.md): a study submitted with the key that names no
-- `notify` of its own is sent to this target, signed with this secret. All three are NULL
-- for a key without one.
ALTER TABLE api_keys ADD COLUMN notify_url TEXT;
-- As in `webhook_targets`: comma-delimited with a comma at each end.
ALTER TABLE api_keys ADD COLUMN notify_events TEXT;
-- `whsec_` + base64 of the signing key, shown once when the key is created.
ALTER TABLE api_keys ADD COLUMN notify_secret TEXT;
