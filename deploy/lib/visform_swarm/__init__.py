"""The visform swarm launcher (deploy/swarm)."""
