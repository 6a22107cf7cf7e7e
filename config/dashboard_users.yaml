# talus-dashboard operators: Argon2id hashes (libsodium crypto_pwhash_str, salt inside).
# Managed with ./talus dashboard-user add|remove|list NAME; never put a password here.
users: []
